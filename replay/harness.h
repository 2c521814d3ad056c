// The in-process nine-instance proof: the master logic (MasterReplay) plus N
// ReplicaCores fed through protocol frames, each replica with its own seeded jitter
// (frame intervals of 5-100 ms of capture time, streams cut at random points including
// mid-command, so any number of commands arrives per frame). Every applied command's
// hash is compared with the master's post hash for that seq. Optional injections
// (bit flips of state, dropped / duplicated / reordered commands) must each be
// rejected at the first command after them and healed by a snapshot.
// Single-threaded, deterministic given (capture, options); no I/O, no clocks.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "record/capture.h"

namespace imc::replay {

struct HarnessOptions {
  std::uint32_t replicas = 8;
  std::uint64_t jitter_seed = 1;
  std::uint32_t min_interval_ms = 5;
  std::uint32_t max_interval_ms = 100;
  // Probability (parts per million) that a replica frame injects a fault; 0 = none.
  std::uint32_t inject_ppm = 0;
  // Called now and then with (capture time done, capture length), for progress bars.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
};

struct Injection {
  std::uint32_t replica = 0;
  std::string what;              // "vertex", ..., "drop", "duplicate", "reorder"
  std::uint64_t after_seq = 0;   // the replica had applied this seq
  std::uint64_t expect_seq = 0;  // the command that must be rejected
  std::optional<std::uint64_t> rejected_seq;
  bool resynced = false;
};

struct Divergence {
  std::uint32_t replica = 0;
  std::uint64_t seq = 0;
  std::string command;              // wire name of the command at seq
  std::uint64_t expected_hash = 0;  // the master's post hash
  std::uint64_t found_hash = 0;
  std::vector<std::string> differences;  // differing elements, master vs replica
};

struct HarnessReport {
  std::uint64_t events = 0;
  std::uint64_t commands = 0;     // the master's log length (incl. SERVER_SHUTDOWN)
  std::uint64_t comparisons = 0;  // per-command hash comparisons made
  std::uint64_t master_seq = 0;
  std::uint64_t master_hash = 0;
  std::vector<std::uint64_t> replica_seq;
  std::vector<std::uint64_t> replica_hash;
  std::uint64_t malformed_replies = 0;
  std::optional<Divergence> divergence;  // the first real one
  std::vector<Injection> injections;
  std::uint64_t detections = 0;          // injections rejected exactly at expect_seq
  std::uint64_t resyncs = 0;             // snapshots restored (all replicas)
  std::uint64_t misses = 0;              // injections rejected late or never
  std::uint64_t false_alarms = 0;        // rejections no injection explains
  std::vector<std::string> notes;        // human-readable events, in order
  [[nodiscard]] bool identical() const;  // every replica at the master's seq and hash
};

[[nodiscard]] base::Result<HarnessReport> run_harness(const record::Capture& capture,
                                                      const HarnessOptions& options);

}  // namespace imc::replay
