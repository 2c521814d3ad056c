#include "replay/harness.h"

#include <algorithm>
#include <deque>

#include "base/rng.h"
#include "master/master_replay.h"
#include "protocol/bytes.h"
#include "protocol/frame.h"
#include "replay/scene_diff.h"
#include "replica/corruption.h"
#include "replica/replica_core.h"

namespace imc::replay {

using base::Rng;  // the one splitmix64 (base/rng.h)

namespace {

constexpr replica::CorruptionKind kStateFaults[] = {
    replica::CorruptionKind::vertex,     replica::CorruptionKind::colour,
    replica::CorruptionKind::freelist,   replica::CorruptionKind::radius,
    replica::CorruptionKind::far_vertex, replica::CorruptionKind::edit_mode,
    replica::CorruptionKind::drag,       replica::CorruptionKind::info,
};
enum class StreamFault { drop, duplicate, reorder };

struct OutFrame {
  protocol::Bytes bytes;
  std::uint64_t seq = 0;  // 0 = a snapshot
};

struct Replica {
  explicit Replica(std::uint64_t seed) : rng(seed) {}
  replica::ReplicaCore core;
  Rng rng;
  std::deque<OutFrame> queue;  // frames not yet (wholly) delivered
  std::size_t partial = 0;     // bytes of queue.front() already delivered
  std::uint64_t next_frame_us = 0;
  std::optional<std::size_t> pending;  // index into report.injections, until resynced
  bool awaiting_snapshot_frame = false;
};

class Harness {
 public:
  Harness(const record::Capture& capture, const HarnessOptions& options)
      : capture_(capture), options_(options), master_(capture.info) {
    Rng seeds(options.jitter_seed);
    for (std::uint32_t i = 0; i < options.replicas; ++i) replicas_.emplace_back(seeds.next64());
    report_.replica_seq.resize(options.replicas);
    report_.replica_hash.resize(options.replicas);
  }

  HarnessReport run() {
    for (Replica& r : replicas_) r.next_frame_us = interval(r);
    broadcast(master_.start());
    const std::uint64_t total = capture_.events.empty() ? 0 : capture_.events.back().time_us;
    std::uint64_t next_progress = 0;
    for (const record::InputEvent& e : capture_.events) {
      ++report_.events;
      broadcast(master_.feed(e));
      for (std::uint32_t i = 0; i < replicas_.size(); ++i) {
        while (replicas_[i].next_frame_us <= e.time_us) {
          frame(i, false);
          replicas_[i].next_frame_us += interval(replicas_[i]);
        }
      }
      if (options_.progress && e.time_us >= next_progress) {
        options_.progress(e.time_us, total);
        next_progress = e.time_us + 1000000;
      }
    }
    broadcast(master_.finish());
    // Deliver everything; a resync may need a few rounds (request, snapshot, restore).
    for (int round = 0; round < 16; ++round) {
      bool busy = false;
      for (std::uint32_t i = 0; i < replicas_.size(); ++i) {
        frame(i, true);
        busy |= !replicas_[i].queue.empty() || replicas_[i].awaiting_snapshot_frame ||
                replicas_[i].core.phase() == replica::ReplicaPhase::awaiting_snapshot;
      }
      if (!busy) break;
    }
    finish();
    return std::move(report_);
  }

 private:
  std::uint64_t interval(Replica& r) {
    return r.rng.between(options_.min_interval_ms, options_.max_interval_ms) * 1000;
  }

  std::uint64_t master_post_hash(std::uint64_t seq) const {
    const auto& entries = master_.core().log().entries;
    return seq >= 1 && seq <= entries.size() ? entries[seq - 1].post_hash : 0;
  }

  void broadcast(const std::vector<protocol::Command>& commands) {
    for (const protocol::Command& c : commands) {
      const protocol::Bytes frame = protocol::encode_frame(c);
      for (Replica& r : replicas_) r.queue.push_back({frame, protocol::sequence_number(c)});
    }
  }

  void note(std::string s) { report_.notes.push_back(std::move(s)); }

  // One replica frame: maybe a stream fault, deliver a random part of what is queued
  // (cut anywhere), then apply command by command, checking each.
  void frame(std::uint32_t index, bool deliver_all) {
    Replica& r = replicas_[index];
    if (!deliver_all && options_.inject_ppm && !r.pending &&
        r.core.phase() == replica::ReplicaPhase::running && !r.awaiting_snapshot_frame &&
        r.rng.chance_ppm(options_.inject_ppm)) {
      inject_stream_fault(index);
    }
    std::size_t total = 0;
    for (const OutFrame& f : r.queue) total += f.bytes.size();
    total -= r.partial;
    std::size_t give = total;
    if (!deliver_all && total > 0 && r.rng.below(2) == 0)
      give = r.rng.below(static_cast<std::uint32_t>(total + 1));
    // Cut what is given into 1..4 pieces at random points.
    const std::uint32_t pieces = give ? 1 + r.rng.below(4) : 0;
    for (std::uint32_t p = 0; p < pieces && give > 0; ++p) {
      const std::size_t n =
          p + 1 == pieces ? give : 1 + r.rng.below(static_cast<std::uint32_t>(give));
      feed(r, n);
      give -= n;
    }
    apply(index);
  }

  void feed(Replica& r, std::size_t n) {
    protocol::Bytes chunk;
    while (n > 0 && !r.queue.empty()) {
      const protocol::Bytes& f = r.queue.front().bytes;
      const std::size_t take = std::min(n, f.size() - r.partial);
      chunk.insert(chunk.end(), f.begin() + static_cast<long>(r.partial),
                   f.begin() + static_cast<long>(r.partial + take));
      r.partial += take;
      n -= take;
      if (r.partial == f.size()) {
        if (r.queue.front().seq == 0) r.awaiting_snapshot_frame = false;
        r.queue.pop_front();
        r.partial = 0;
      }
    }
    if (auto s = r.core.receive_bytes(chunk); !s) note("stream error: " + s.error().message());
  }

  void apply(std::uint32_t index) {
    Replica& r = replicas_[index];
    replica::ReplicaCounters before = r.core.counters();
    while (r.core.step()) {
      const replica::ReplicaCounters& now = r.core.counters();
      if (now.rejected > before.rejected) {
        if (auto rejection = r.core.take_last_rejection()) rejected(index, *rejection);
      }
      if (now.resyncs > before.resyncs) resynced(index);
      if (now.applied > before.applied) applied(index);
      before = now;
    }
    for (const protocol::Command& c : r.core.take_outbox()) {
      if (std::holds_alternative<protocol::SnapshotRequest>(c)) {
        protocol::Command snap = protocol::Snapshot{master_.core().snapshot()};
        r.queue.push_back({protocol::encode_frame(snap), 0});
        r.awaiting_snapshot_frame = true;
      }
    }
    for (std::string& line : r.core.take_log())
      note("replica " + std::to_string(index) + ": " + line);
  }

  void applied(std::uint32_t index) {
    Replica& r = replicas_[index];
    const std::uint64_t seq = r.core.scene().last_seq();
    const std::uint64_t hash = r.core.scene().hash();
    ++report_.comparisons;
    if (hash != master_post_hash(seq) && !report_.divergence) {
      Divergence d;
      d.replica = index;
      d.seq = seq;
      d.command =
          std::string(protocol::command_name(master_.core().log().entries[seq - 1].command));
      d.expected_hash = master_post_hash(seq);
      d.found_hash = hash;
      replica::Scene reference;
      for (std::uint64_t s = 1; s <= seq; ++s)
        (void)reference.apply(master_.core().log().entries[s - 1].command);
      d.differences = scene_differences(reference, r.core.scene());
      report_.divergence = std::move(d);
    }
    // No state fault after SERVER_SHUTDOWN: no later command could detect it.
    if (options_.inject_ppm && !r.pending && !r.core.scene().is_shut_down() &&
        r.rng.chance_ppm(options_.inject_ppm)) {
      inject_state_fault(index);
    }
  }

  void rejected(std::uint32_t index, const replica::Rejection& rejection) {
    Replica& r = replicas_[index];
    if (r.pending && !report_.injections[*r.pending].rejected_seq) {
      Injection& inj = report_.injections[*r.pending];
      inj.rejected_seq = rejection.seq;
      if (rejection.seq == inj.expect_seq) {
        ++report_.detections;
      } else {
        ++report_.misses;
        note("injection " + inj.what + " in replica " + std::to_string(index) + " after seq " +
             std::to_string(inj.after_seq) + " detected at seq " + std::to_string(rejection.seq) +
             ", expected " + std::to_string(inj.expect_seq));
      }
      return;
    }
    if (r.pending) return;  // commands after the detection, before the snapshot
    ++report_.false_alarms;
    note("false alarm in replica " + std::to_string(index) + ": " + rejection.message());
  }

  void resynced(std::uint32_t index) {
    Replica& r = replicas_[index];
    ++report_.resyncs;
    const std::uint64_t seq = r.core.scene().last_seq();
    if (r.core.scene().hash() != master_post_hash(seq)) {
      note("replica " + std::to_string(index) + " restored seq " + std::to_string(seq) +
           " with a wrong hash");
      return;
    }
    if (r.pending) {
      report_.injections[*r.pending].resynced = true;
      r.pending.reset();
    }
  }

  void inject_state_fault(std::uint32_t index) {
    Replica& r = replicas_[index];
    const replica::CorruptionKind kind = kStateFaults[r.rng.below(std::size(kStateFaults))];
    replica::Scene& scene = r.core.mutable_scene_for_corruption();
    const std::uint64_t before = scene.hash();
    if (!replica::corrupt(scene, kind, r.rng.next64())) return;  // nothing of that kind yet
    if (scene.hash() == before) {
      note("corruption " + std::string(replica::corruption_name(kind)) +
           " left the hash unchanged");
      return;
    }
    const std::uint64_t seq = scene.last_seq();
    report_.injections.push_back(
        {index, std::string(replica::corruption_name(kind)), seq, seq + 1, {}, false});
    r.pending = report_.injections.size() - 1;
  }

  void inject_stream_fault(std::uint32_t index) {
    Replica& r = replicas_[index];
    // Whole command frames not yet started, with a command frame after them.
    const std::size_t first = r.partial ? 1 : 0;
    std::vector<std::size_t> candidates;
    for (std::size_t i = first; i + 1 < r.queue.size(); ++i) {
      if (r.queue[i].seq == 0 || r.queue[i + 1].seq == 0) return;  // a snapshot is on its way
      candidates.push_back(i);
    }
    if (candidates.empty()) return;
    const std::size_t at = candidates[r.rng.below(static_cast<std::uint32_t>(candidates.size()))];
    const auto fault = static_cast<StreamFault>(r.rng.below(3));
    const std::uint64_t seq = r.queue[at].seq;
    const std::uint64_t applied = r.core.scene().last_seq();
    Injection inj{index, "", applied, 0, {}, false};
    switch (fault) {
      case StreamFault::drop:
        inj.what = "drop";
        inj.expect_seq = r.queue[at + 1].seq;
        r.queue.erase(r.queue.begin() + static_cast<long>(at));
        break;
      case StreamFault::duplicate:
        inj.what = "duplicate";
        inj.expect_seq = seq;
        r.queue.insert(r.queue.begin() + static_cast<long>(at + 1), r.queue[at]);
        break;
      case StreamFault::reorder:
        inj.what = "reorder";
        inj.expect_seq = r.queue[at + 1].seq;
        std::swap(r.queue[at], r.queue[at + 1]);
        break;
    }
    inj.after_seq = seq - 1;
    report_.injections.push_back(inj);
    r.pending = report_.injections.size() - 1;
  }

  void finish() {
    report_.commands = master_.core().log().entries.size();
    report_.master_seq = master_.core().last_seq();
    report_.master_hash = master_.core().scene().hash();
    report_.malformed_replies = master_.malformed_replies();
    for (std::uint32_t i = 0; i < replicas_.size(); ++i) {
      report_.replica_seq[i] = replicas_[i].core.scene().last_seq();
      report_.replica_hash[i] = replicas_[i].core.scene().hash();
      if (replicas_[i].pending) {
        Injection& inj = report_.injections[*replicas_[i].pending];
        if (!inj.rejected_seq) {
          ++report_.misses;
          note("injection " + inj.what + " in replica " + std::to_string(i) + " after seq " +
               std::to_string(inj.after_seq) + " was never detected");
        }
      }
    }
  }

  const record::Capture& capture_;
  HarnessOptions options_;
  master::MasterReplay master_;
  std::vector<Replica> replicas_;
  HarnessReport report_;
};

}  // namespace

bool HarnessReport::identical() const {
  for (std::size_t i = 0; i < replica_hash.size(); ++i) {
    if (replica_seq[i] != master_seq || replica_hash[i] != master_hash) return false;
  }
  return !divergence.has_value();
}

base::Result<HarnessReport> run_harness(const record::Capture& capture,
                                        const HarnessOptions& options) {
  if (!capture.initial_scene.empty()) {
    return base::Error{base::ErrorKind::bad_value,
                       "capture",
                       {},
                       "initial scene",
                       "the default start scene (empty)",
                       std::to_string(capture.initial_scene.size()) + " bytes"};
  }
  if (options.min_interval_ms == 0 || options.max_interval_ms < options.min_interval_ms) {
    return base::Error{
        base::ErrorKind::bad_value,
        "harness options",
        {},
        "frame interval",
        "0 < min <= max",
        std::to_string(options.min_interval_ms) + ".." + std::to_string(options.max_interval_ms)};
  }
  return Harness(capture, options).run();
}

}  // namespace imc::replay
