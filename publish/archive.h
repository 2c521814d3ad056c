// The session log as an archive (docs/nats.md): the capture a publishing master wrote
// to imc.<SESSION>.capture, read back whole, for imc-replay (run, verify, chain, info,
// render) as if it were the file imc-master --record writes.
#pragma once

#include <string>

#include "base/error.h"
#include "protocol/command.h"

namespace imc::publish {

// `url` is nats://HOST:PORT[,...]/SESSION. The capture's bytes (every piece, in order);
// an error when the session's stream or its capture is missing.
[[nodiscard]] base::Result<protocol::Bytes> fetch_capture(const std::string& url);

}  // namespace imc::publish
