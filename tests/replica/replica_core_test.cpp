// ReplicaCore: batching independence, rejection -> report + snapshot request -> resync,
// dropped / duplicated / reordered commands, late join, byte streams cut anywhere.
#include "replica/replica_core.h"

#include <doctest/doctest.h>

#include <random>

#include "protocol/frame.h"
#include "protocol/snapshot_blob.h"
#include "replica/corruption.h"
#include "tests/replica/scene_fixture.h"

namespace imc::replica {
namespace {

using namespace protocol;

Bytes snapshot_of(const Scene& s) {  // as the master encodes it: mesh records as columns
  const SnapshotContents c{s.last_seq(), s.hash(), s.to_bytes()};
  return encode_snapshot(c, 1, Scene::snapshot_sections(c.raw));
}

struct Session {
  Scene master;
  std::vector<Command> commands;
  Session() { commands = testing::scripted_session(master); }
};

const Session& session() {
  static const Session s;
  return s;
}

// Feeds the commands in random batches, draining once per "frame".
void feed_batched(ReplicaCore& r, const std::vector<Command>& commands, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::size_t i = 0;
  while (i < commands.size()) {
    const std::size_t n = rng() % 5;  // 0..4 commands arrive before this frame
    for (std::size_t k = 0; k < n && i < commands.size(); ++k) r.receive(commands[i++]);
    r.drain();
  }
  r.drain();
}

TEST_CASE("replica core: random batching never changes the result") {
  const Session& s = session();
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    ReplicaCore r;
    feed_batched(r, s.commands, seed);
    CHECK(r.scene().hash() == s.master.hash());
    CHECK(r.counters().applied == s.commands.size());
    CHECK(r.counters().rejected == 0);
    CHECK(r.phase() == ReplicaPhase::running);
    CHECK(r.take_outbox().empty());
  }
}

TEST_CASE("replica core: frames cut at random byte positions decode to the same scene") {
  const Session& s = session();
  Bytes stream;
  FrameOptions opts;
  opts.checksum = true;
  for (const Command& c : s.commands) {
    const Bytes f = encode_frame(c, opts);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  std::mt19937_64 rng(7);
  ReplicaCore r;
  std::size_t at = 0;
  while (at < stream.size()) {
    const std::size_t n = std::min<std::size_t>(stream.size() - at, 1 + rng() % 97);
    REQUIRE(r.receive_bytes(std::span(stream).subspan(at, n)).ok());
    at += n;
    if (rng() % 2) r.drain();
  }
  r.drain();
  CHECK(r.scene().hash() == s.master.hash());
  CHECK(r.counters().stream_errors == 0);
}

// Runs the session with `mutate` applied to the replica right after applying `seq`;
// the master answers every SNAPSHOT_REQUEST with its snapshot at the point it has
// reached. Returns the replica.
template <class Mutate>
ReplicaCore run_with_fault(std::uint64_t seq, Mutate&& mutate) {
  const Session& s = session();
  Scene master;
  ReplicaCore r;
  for (const Command& c : s.commands) {
    REQUIRE(master.apply(c).ok());
    r.receive(c);
    r.drain();
    if (sequence_number(c) == seq) mutate(r);
    for (const Command& m : r.take_outbox()) {
      if (std::holds_alternative<SnapshotRequest>(m)) r.receive(Snapshot{snapshot_of(master)});
    }
  }
  r.drain();
  return r;
}

TEST_CASE("replica core: each corruption is caught by the very next command and resynced") {
  const Session& s = session();
  for (CorruptionKind kind :
       {CorruptionKind::vertex, CorruptionKind::colour, CorruptionKind::freelist,
        CorruptionKind::radius, CorruptionKind::far_vertex, CorruptionKind::edit_mode,
        CorruptionKind::drag, CorruptionKind::info}) {
    CAPTURE(corruption_name(kind));
    const std::uint64_t at = 6;  // in the middle of the blob drag
    std::optional<Rejection> first;
    const Session& ss = s;
    Scene master;
    ReplicaCore r;
    for (const Command& c : ss.commands) {
      REQUIRE(master.apply(c).ok());
      r.receive(c);
      r.drain();
      if (sequence_number(c) == at)
        REQUIRE(corrupt(r.mutable_scene_for_corruption(), kind, 3).ok());
      if (auto rej = r.take_last_rejection(); rej && !first) first = rej;
      for (const Command& m : r.take_outbox()) {
        if (std::holds_alternative<SnapshotRequest>(m)) r.receive(Snapshot{snapshot_of(master)});
      }
    }
    r.drain();
    REQUIRE(first.has_value());
    CHECK(first->seq == at + 1);  // 0 commands late
    CHECK(first->differences[0].field == "pre_state_hash");
    CHECK(r.counters().rejected == 1);
    CHECK(r.counters().resyncs == 1);
    CHECK(r.scene().hash() == s.master.hash());
    CHECK(r.scene().to_bytes() == s.master.to_bytes());
  }
}

TEST_CASE(
    "replica core: a rejection sends DIVERGENCE_REPORT then SNAPSHOT_REQUEST and holds later "
    "commands") {
  const Session& s = session();
  ReplicaCore r;
  r.receive(s.commands[0]);
  r.drain();
  REQUIRE(corrupt(r.mutable_scene_for_corruption(), CorruptionKind::radius).ok());
  r.receive(s.commands[1]);
  r.receive(s.commands[2]);
  r.drain();
  CHECK(r.phase() == ReplicaPhase::awaiting_snapshot);
  const auto out = r.take_outbox();
  REQUIRE(out.size() == 2);
  const auto& report = std::get<DivergenceReport>(out[0]);
  CHECK(report.seq == 2);
  CHECK(report.command == command_id(s.commands[1]));
  CHECK(std::get<SnapshotRequest>(out[1]).last_applied_seq == 1);
  const auto log = r.take_log();
  REQUIRE(log.size() == 1);
  CHECK(log[0].find("seq 2 SET_CURSOR_RADIUS rejected: pre_state_hash expected ") == 0);
  // A snapshot from the master at seq 2 (it has applied 1 and 2): 2 is discarded, 3 applies.
  Scene master;
  REQUIRE(master.apply(s.commands[0]).ok());
  REQUIRE(master.apply(s.commands[1]).ok());
  r.receive(Snapshot{snapshot_of(master)});
  r.drain();
  CHECK(r.phase() == ReplicaPhase::running);
  CHECK(r.scene().last_seq() == 3);
  CHECK(r.counters().discarded == 1);
  REQUIRE(master.apply(s.commands[2]).ok());
  CHECK(r.scene().hash() == master.hash());
}

TEST_CASE("replica core: dropped, duplicated and reordered commands are detected") {
  const Session& s = session();
  auto first_rejection = [&](std::vector<Command> stream) {
    ReplicaCore r;
    for (const Command& c : stream) r.receive(c);
    r.drain();
    auto rej = r.take_last_rejection();
    REQUIRE(rej.has_value());
    return rej->message();
  };
  std::vector<Command> dropped(s.commands.begin(), s.commands.begin() + 6);
  dropped.erase(dropped.begin() + 3);
  CHECK(first_rejection(dropped).find(
            "seq 5 ACTION rejected: seq expected 4 found 5; pre_state_hash") == 0);
  std::vector<Command>
      duplicated;  // 1 2 3 3 4 (built by index: gcc 12 -Warray-bounds misfires on insert)
  for (std::size_t i : {0u, 1u, 2u, 2u, 3u}) duplicated.push_back(s.commands[i]);
  CHECK(first_rejection(duplicated)
            .find("seq 3 CREATE rejected: seq expected 4 found 3; pre_state_hash") == 0);
  std::vector<Command> reordered(s.commands.begin(), s.commands.begin() + 5);
  std::swap(reordered[3], reordered[4]);
  CHECK(first_rejection(reordered).find("seq 5 ACTION rejected: seq expected 4 found 5") == 0);
}

TEST_CASE("replica core: a corrupt or mismatching snapshot is refused and asked for again") {
  const Session& s = session();
  ReplicaCore r(ReplicaOptions{.late_join = true});
  auto out = r.take_outbox();
  REQUIRE(out.size() == 1);
  CHECK(std::get<SnapshotRequest>(out[0]).last_applied_seq == 0);
  Bytes blob = snapshot_of(s.master);
  blob[blob.size() / 2] ^= 0x40;
  r.receive(Snapshot{blob});
  r.drain();
  CHECK(r.counters().snapshot_failures == 1);
  CHECK(r.phase() == ReplicaPhase::awaiting_snapshot);
  CHECK(r.take_log()[0].find("snapshot refused: ") == 0);
  CHECK(std::holds_alternative<SnapshotRequest>(r.take_outbox().at(0)));
  // A blob whose header hash lies about its content.
  SnapshotContents lie{s.master.last_seq(), s.master.hash() ^ 1, s.master.to_bytes()};
  r.receive(Snapshot{encode_snapshot(lie)});
  r.drain();
  CHECK(r.counters().snapshot_failures == 2);
  // Late join: commands that arrive before the snapshot are held; those after its point apply.
  Scene master;
  for (std::size_t i = 0; i < 10; ++i) REQUIRE(master.apply(s.commands[i]).ok());
  for (std::size_t i = 5; i < 12; ++i) r.receive(s.commands[i]);
  r.receive(Snapshot{snapshot_of(master)});
  for (std::size_t i = 12; i < s.commands.size(); ++i) r.receive(s.commands[i]);
  r.drain();
  CHECK(r.counters().resyncs == 1);
  CHECK(r.counters().discarded == 5);
  CHECK(r.scene().hash() == s.master.hash());
}

TEST_CASE("replica core: SERVER_SHUTDOWN stops the replica at the same seq") {
  Scene master;
  ReplicaCore r;
  r.receive(testing::stamp(master, SetColor{.color = {1, 1, 0, 1}}));
  r.receive(testing::stamp(master, ServerShutdown{}));
  r.receive(SetColor{.seq = 3});
  r.drain();
  CHECK(r.phase() == ReplicaPhase::shut_down);
  CHECK(r.scene().last_seq() == 2);
  CHECK(r.scene().hash() == master.hash());
  CHECK(r.status() == ReplicaStatus{2, master.hash()});
}

}  // namespace
}  // namespace imc::replica

namespace imc::replica {
namespace {

TEST_CASE(
    "replica core: seeded jitter with a corruption and late snapshot replies always ends "
    "identical") {
  const Session& s = session();
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    CAPTURE(seed);
    std::mt19937_64 rng(seed);
    const std::uint64_t at = 3 + rng() % (s.commands.size() - 4);
    const auto kind = static_cast<CorruptionKind>(rng() % 8);
    Scene master;
    ReplicaCore r;
    std::size_t sent = 0;
    int reply_in = -1;  // frames until the master answers a snapshot request
    bool corrupted = false;
    std::optional<Rejection> first;
    while (sent < s.commands.size() || r.queued() > 0 || reply_in >= 0) {
      const std::size_t n = rng() % 4;
      for (std::size_t k = 0; k < n && sent < s.commands.size(); ++k) {
        REQUIRE(master.apply(s.commands[sent]).ok());
        r.receive(s.commands[sent++]);
      }
      if (reply_in == 0) r.receive(Snapshot{snapshot_of(master)});
      if (reply_in >= 0) --reply_in;
      while (r.step()) {
        if (!corrupted && r.scene().last_seq() == at) {
          corrupted = corrupt(r.mutable_scene_for_corruption(), kind, seed).ok();
        }
      }
      if (auto rej = r.take_last_rejection(); rej && !first) first = rej;
      for (const Command& m : r.take_outbox()) {
        if (std::holds_alternative<SnapshotRequest>(m)) reply_in = static_cast<int>(rng() % 4);
      }
    }
    REQUIRE(corrupted);
    REQUIRE(first.has_value());
    CHECK(first->seq == at + 1);
    CHECK(r.counters().rejected == 1);
    CHECK(r.counters().resyncs == 1);
    CHECK(r.scene().hash() == s.master.hash());
  }
}

}  // namespace
}  // namespace imc::replica
