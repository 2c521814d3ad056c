// ReplicaCore: a replica's protocol state machine without I/O (DESIGN.md §5). The
// program (or an in-process harness) feeds it decoded commands or raw stream bytes as
// they arrive and calls drain() at the start of each frame; it applies what arrived
// one command at a time, so batching never changes the result. On a rejection it puts
// DIVERGENCE_REPORT and SNAPSHOT_REQUEST into its outbox, applies nothing until a
// snapshot restores it, then continues. Single-threaded; the Scene it owns is on the
// replicated path, the queueing around it is not.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "protocol/command.h"
#include "protocol/frame.h"
#include "protocol/limits.h"
#include "protocol/snapshot_blob.h"
#include "replica/scene.h"

namespace imc::replica {

struct ReplicaOptions {
  bool late_join = false;  // start by requesting a snapshot instead of from seq 1
  protocol::Limits limits{};
  std::size_t max_buffered_commands = 1u << 16;  // while waiting for a snapshot
};

struct ReplicaCounters {
  std::uint64_t applied = 0;            // commands applied to the Scene
  std::uint64_t rejected = 0;           // commands that failed validation
  std::uint64_t resyncs = 0;            // snapshots restored and verified
  std::uint64_t snapshot_failures = 0;  // snapshots refused (corrupt, wrong hash)
  std::uint64_t discarded = 0;          // replicated commands at or before a snapshot point
  std::uint64_t overflowed = 0;         // commands dropped because the buffer was full
  std::uint64_t stream_errors = 0;      // undecodable frames / commands
  bool operator==(const ReplicaCounters&) const = default;
};

enum class ReplicaPhase : std::uint8_t {
  running,            // applying commands
  awaiting_snapshot,  // after a rejection or at a late join
  shut_down,          // SERVER_SHUTDOWN applied
};

class ReplicaCore {
 public:
  explicit ReplicaCore(ReplicaOptions options = {});

  // Queues one decoded command (replicated, SNAPSHOT or other session command).
  void receive(protocol::Command command);
  // Feeds raw stream bytes (frames, protocol/frame.h) cut anywhere. An undecodable
  // frame or command is logged and counted; a broken framing makes the stream
  // unusable, so it returns the error and the program reconnects (reset_stream()).
  base::Status receive_bytes(std::span<const std::uint8_t> bytes);
  void reset_stream();

  // Applies the next queued command; false when the queue is empty.
  bool step();
  // Applies everything queued now (one frame); returns how many were applied.
  std::size_t drain();

  // Asks for a snapshot again (the program calls it when one is overdue).
  void request_snapshot();

  // Messages for the master (DIVERGENCE_REPORT, SNAPSHOT_REQUEST), oldest first.
  [[nodiscard]] std::vector<protocol::Command> take_outbox();
  // Human-readable events (rejections, restores, refused snapshots) for the log.
  [[nodiscard]] std::vector<std::string> take_log();

  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] ReplicaPhase phase() const { return phase_; }
  [[nodiscard]] const ReplicaCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t queued() const { return queue_.size(); }
  [[nodiscard]] protocol::ReplicaStatus status() const;
  // The first rejection seen since the last take (for harness reports).
  [[nodiscard]] std::optional<Rejection> take_last_rejection();

  // Test-only (imc-replica --corrupt-at, replay fuzzing): the Scene to corrupt.
  Scene& mutable_scene_for_corruption() { return scene_; }

 private:
  void handle(protocol::Command& command);
  void restore(const protocol::Snapshot& snapshot);
  void reject(const Rejection& rejection);

  ReplicaOptions options_;
  Scene scene_;
  ReplicaPhase phase_ = ReplicaPhase::running;
  std::deque<protocol::Command> queue_;  // arrived, not yet handled
  std::deque<protocol::Command> held_;   // replicated commands held while awaiting
  protocol::FrameDecoder decoder_;
  ReplicaCounters counters_;
  std::vector<protocol::Command> outbox_;
  std::vector<std::string> log_;
  std::optional<Rejection> last_rejection_;
  std::uint64_t snapshot_point_ = 0;  // seq of the last restored snapshot
  // Restore buffers kept between snapshots (not state): the inflated raw bytes, and
  // the Scene a restore replaced, whose mesh memory the next restore decodes into,
  // so a resync writes into memory already mapped instead of faulting in ~4 bytes
  // of fresh pages per raw byte (costly in a VM). About one mesh's memory extra.
  protocol::SnapshotContents restore_buffer_;
  Scene spare_;
};

}  // namespace imc::replica
