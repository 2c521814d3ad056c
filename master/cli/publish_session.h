// imc-master --publish / [publish] nats (docs/nats.md): the session log's publisher
// wired into the live master's hooks. Built without libnats, asking for it is an error.
#pragma once

#include <memory>
#include <string>

#include "base/error.h"
#include "config/config.h"
#include "master/net/live_master.h"
#include "record/capture.h"

namespace imc::master::cli {

class PublishSession {
 public:
  struct Impl;
  explicit PublishSession(std::unique_ptr<Impl> impl);
  ~PublishSession();
  PublishSession(PublishSession&&) noexcept;
  // Publishes what waits (bounded) and logs the stream's counters.
  void finish();

 private:
  std::unique_ptr<Impl> impl_;
};

// `url` (--publish) or else config [publish] nats; empty both: no publishing (nullptr).
// The session is the URL's /SESSION or the session start ("s20261217T044501Z"). Chains
// hooks.on_command (after what is there) and sets on_keyframe / keyframe_wanted; the
// session's capture (header `info`) goes to the stream too, through hooks.on_input and
// on_operator (chained the same way).
[[nodiscard]] base::Result<std::unique_ptr<PublishSession>> attach_publish(
    const std::string& url, const config::Config& config, const record::CaptureInfo& info,
    net::LiveMasterOptions& options, net::LiveMasterHooks& hooks);

}  // namespace imc::master::cli
