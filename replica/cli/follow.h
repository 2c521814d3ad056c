// imc-replica --follow nats://HOST:PORT/SESSION (docs/nats.md): the replica fed from the
// session log on NATS JetStream instead of the master (publish/follower.h), headless or
// in the replica's window (any screen and eye of the configuration, without head
// tracking: the room's default eye); prints the same `final` line (and --json
// counters). Built without libnats, an error.
#pragma once

#include <functional>
#include <string>

#include "replica/scene.h"

namespace imc::replica::cli {

struct FollowFlags {
  std::string url;
  double exit_after_s = 0.0;
  bool json = false;
  bool corrupt_keyframe = false;  // test-only: flip a byte of the first keyframe read
  // The window (imc-replica without --headless): its frames and gallery thumbnails.
  std::function<bool(const Scene&, bool last)> on_frame;
  std::function<void(const Scene&)> on_applied;
};

// The program's exit status: 0, 1 (the stream failed), 2 (a bad URL or no NATS).
int follow_main(const FollowFlags& flags);

}  // namespace imc::replica::cli
