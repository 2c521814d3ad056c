// NatsLink's inside (publish/ only): the C client's handles and its error texts.
#pragma once

#include <nats/nats.h>

#include <string>

#include "base/error.h"
#include "publish/nats_stream.h"

namespace imc::publish {

struct NatsLink::Impl {
  natsOptions* options = nullptr;
  natsConnection* connection = nullptr;
  jsCtx* js = nullptr;
  ~Impl();
};

// "what: <natsStatus text>" (plus the JetStream error code when there is one).
[[nodiscard]] base::Error nats_error(const std::string& what, natsStatus s,
                                     jsErrCode code = static_cast<jsErrCode>(0));

}  // namespace imc::publish
