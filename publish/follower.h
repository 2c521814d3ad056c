// Follower: a replica fed from the session log instead of the master (docs/nats.md).
// It starts from the stream's newest keyframe (or the stream's first command when
// there is none) and follows the command subject live through an ordered JetStream
// consumer; every command goes through a ReplicaCore, so it is checked as a replica
// checks it (seq, pre-state hash, check data). A rejection is resolved from the stream:
// the newest keyframe and the commands after it, never by asking the master. A keyframe
// the core refuses (corrupt, wrong hash) sends it to the stream's first command instead.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/error.h"
#include "protocol/limits.h"
#include "publish/nats_stream.h"
#include "replica/replica_core.h"
#include "replica/scene.h"

namespace imc::publish {

struct FollowOptions {
  std::vector<std::string> servers;
  StreamNames names;
  double exit_after_s = 0.0;   // 0: until SERVER_SHUTDOWN
  int stream_wait_ms = 10000;  // how long to wait for the session's stream to appear
  protocol::Limits limits{};
  // Test-only (imc-replica --corrupt-keyframe): flip one byte of the first keyframe read.
  bool corrupt_first_keyframe = false;
  // Called after each applied command (the window's gallery thumbnails), when set.
  std::function<void(const replica::Scene&)> on_applied;
  // The program's frame (a window), when set: every frame_interval_ms while following
  // and once more with `last` at the end. False: stop ("window closed").
  std::function<bool(const replica::Scene&, bool last)> on_frame;
  int frame_interval_ms = 16;
};

struct FollowResult {
  std::uint64_t seq = 0;
  std::uint64_t hash = 0;             // Scene::content_hash, as the `final` lines print it
  replica::ReplicaCounters counters;  // summed over every ReplicaCore of the run
  std::uint64_t keyframe_starts = 0;  // (re)starts from a keyframe
  std::uint64_t stream_starts = 0;    // (re)starts from the stream's first command
  std::uint64_t keyframes_refused = 0;
  std::uint64_t divergences = 0;  // rejections resolved from the stream
  bool shut_down = false;         // SERVER_SHUTDOWN applied
};

// A keyframe as read back from the stream: its blob, its command seq, and the stream
// sequence of its last chunk (the commands after it follow that).
struct Keyframe {
  std::uint64_t seq = 0;
  std::uint64_t last_stream_seq = 0;
  protocol::Bytes blob;
};
// The newest complete keyframe; nullopt when the stream holds none.
[[nodiscard]] base::Result<std::optional<Keyframe>> newest_keyframe(NatsLink& link,
                                                                    const StreamNames& names);

[[nodiscard]] base::Result<FollowResult> run_follow(const FollowOptions& options);

// "final seq=N hash=H" as imc-replica prints it, and the JSON counters.
[[nodiscard]] std::string final_line(const FollowResult& r);
[[nodiscard]] std::string json_report(const FollowResult& r);

}  // namespace imc::publish
