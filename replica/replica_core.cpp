// The replica's protocol state machine (see replica_core.h).
#include "replica/replica_core.h"

#include <utility>

#include "protocol/bytes.h"
#include "protocol/snapshot_blob.h"

namespace imc::replica {

ReplicaCore::ReplicaCore(ReplicaOptions options) : options_(options), decoder_(options.limits) {
  if (options_.late_join) request_snapshot();
}

void ReplicaCore::receive(protocol::Command command) {
  queue_.push_back(std::move(command));
}

base::Status ReplicaCore::receive_bytes(std::span<const std::uint8_t> bytes) {
  decoder_.feed(bytes);
  while (auto next = decoder_.next()) {
    if (!next->ok()) {
      ++counters_.stream_errors;
      log_.push_back("stream: " + next->error().message());
      return next->error();
    }
    auto command = protocol::decode_command(next->value(), options_.limits, protocol::Peer::server);
    if (!command) {
      // The framing is intact, so only this command is lost; the next one's seq shows the gap.
      ++counters_.stream_errors;
      log_.push_back("stream: " + command.error().message());
      continue;
    }
    receive(std::move(command.value()));
  }
  return base::Ok{};
}

void ReplicaCore::reset_stream() {
  decoder_.reset(0);
}

bool ReplicaCore::step() {
  if (queue_.empty()) return false;
  protocol::Command command = std::move(queue_.front());
  queue_.pop_front();
  handle(command);
  return true;
}

std::size_t ReplicaCore::drain() {
  const std::uint64_t before = counters_.applied;
  while (step()) {
  }
  return static_cast<std::size_t>(counters_.applied - before);
}

void ReplicaCore::request_snapshot() {
  if (phase_ == ReplicaPhase::shut_down) return;
  phase_ = ReplicaPhase::awaiting_snapshot;
  outbox_.push_back(protocol::SnapshotRequest{scene_.last_seq()});
}

std::vector<protocol::Command> ReplicaCore::take_outbox() {
  return std::exchange(outbox_, {});
}
std::vector<std::string> ReplicaCore::take_log() {
  return std::exchange(log_, {});
}
std::optional<Rejection> ReplicaCore::take_last_rejection() {
  return std::exchange(last_rejection_, std::nullopt);
}

protocol::ReplicaStatus ReplicaCore::status() const {
  return protocol::ReplicaStatus{scene_.last_seq(), scene_.hash()};
}

void ReplicaCore::handle(protocol::Command& command) {
  if (phase_ == ReplicaPhase::shut_down) return;
  if (auto* snapshot = std::get_if<protocol::Snapshot>(&command)) {
    if (phase_ == ReplicaPhase::awaiting_snapshot) {
      restore(*snapshot);
    } else {
      log_.push_back("snapshot ignored: none was requested (at seq " +
                     std::to_string(scene_.last_seq()) + ")");
    }
    return;
  }
  if (!protocol::is_replicated(command)) return;  // handshake etc. belong to the program
  if (phase_ == ReplicaPhase::awaiting_snapshot) {
    if (held_.size() >= options_.max_buffered_commands) {
      held_.pop_front();
      ++counters_.overflowed;
    }
    held_.push_back(std::move(command));
    return;
  }
  if (protocol::sequence_number(command) <= snapshot_point_) {
    ++counters_.discarded;  // sent before the snapshot we restored; already in the state
    return;
  }
  ApplyResult result = scene_.apply(command);
  if (!result) {
    reject(result.rejection());
    held_.push_back(std::move(command));  // kept in case the snapshot predates it
    return;
  }
  ++counters_.applied;
  if (scene_.is_shut_down()) phase_ = ReplicaPhase::shut_down;
}

void ReplicaCore::reject(const Rejection& rejection) {
  ++counters_.rejected;
  log_.push_back(rejection.message());
  if (!last_rejection_) last_rejection_ = rejection;
  outbox_.push_back(rejection.to_report());
  request_snapshot();
}

void ReplicaCore::restore(const protocol::Snapshot& snapshot) {
  // One pass over the raw bytes: from_bytes decodes, checks the structure and takes
  // the hash chunks from the bytes, so scene.hash() below is the hash of what came
  // (decode_snapshot's hasher would hash the same bytes a second time).
  auto refuse = [&](const std::string& why) {
    ++counters_.snapshot_failures;
    log_.push_back("snapshot refused: " + why);
    request_snapshot();
  };
  const base::Status decoded =
      protocol::decode_snapshot_into(snapshot.blob, options_.limits, restore_buffer_);
  if (!decoded) return refuse(decoded.error().message());
  const protocol::SnapshotContents& contents = restore_buffer_;
  auto restored = Scene::from_bytes(contents.raw, std::move(spare_));
  spare_ = Scene{};
  if (!restored) return refuse(restored.error().message());
  Scene& scene = restored.value();
  if (scene.hash() != contents.state_hash) {
    return refuse("restored scene hashes to " + protocol::hex64(scene.hash()) + ", blob says " +
                  protocol::hex64(contents.state_hash));
  }
  if (scene.last_seq() != contents.seq) {
    return refuse("restored scene is at seq " + std::to_string(scene.last_seq()) + ", blob says " +
                  std::to_string(contents.seq));
  }
  std::swap(scene_, scene);
  spare_ = std::move(scene);  // the replaced state: memory for the next restore
  snapshot_point_ = scene_.last_seq();
  phase_ = scene_.is_shut_down() ? ReplicaPhase::shut_down : ReplicaPhase::running;
  ++counters_.resyncs;
  log_.push_back("snapshot restored at seq " + std::to_string(scene_.last_seq()) + " hash " +
                 protocol::hex64(scene_.hash()));
  // Held commands arrived before everything still queued: those after the snapshot
  // point go first, in arrival order; those at or before it are already in the state.
  std::deque<protocol::Command> keep;
  for (protocol::Command& c : held_) {
    if (protocol::sequence_number(c) <= scene_.last_seq()) {
      ++counters_.discarded;
    } else {
      keep.push_back(std::move(c));
    }
  }
  held_.clear();
  for (auto it = keep.rbegin(); it != keep.rend(); ++it) queue_.push_front(std::move(*it));
}

}  // namespace imc::replica
