// Command logs: round trip, keyframe lookup, and the hash chain the reader enforces.
#include <doctest/doctest.h>

#include "protocol/bytes.h"
#include "record/command_log.h"

using namespace imc::record;
namespace p = imc::protocol;

namespace {

// A chain of n commands whose "state hash" is a simple function of seq (the format
// does not care how hashes are made).
CommandLog sample_log(std::uint64_t n) {
  CommandLog log;
  log.session_name = "test";
  log.initial_hash = 0x1000;
  log.keyframes.push_back({0, 0x1000, Bytes{1, 2, 3}});
  std::uint64_t hash = log.initial_hash;
  for (std::uint64_t seq = 1; seq <= n; ++seq) {
    p::Command c;
    if (seq % 2) {
      c = p::SetCursorRadius{seq, 0.01f * static_cast<float>(seq), hash};
    } else {
      c = p::SetColor{seq, {0.5f, 0.25f, 0.125f, 1.0f}, hash};
    }
    hash = hash * 31 + seq;
    log.append(c, hash);
    if (seq % 100 == 0) log.keyframes.push_back({seq, hash, Bytes(seq / 10, 7)});
  }
  return log;
}

}  // namespace

TEST_CASE("command log: encode and read give back the chain and the keyframes") {
  const CommandLog log = sample_log(250);
  const CommandLogRead r = read_command_log(encode_command_log(log));
  REQUIRE(r.complete());
  CHECK(r.log == log);
  CHECK(r.log.keyframes.size() == 3);
}

TEST_CASE("command log: a replay of seq N starts from the last keyframe before it") {
  const CommandLog log = sample_log(250);
  CHECK(keyframe_before(log, 1)->seq == 0);
  CHECK(keyframe_before(log, 100)->seq == 0);
  CHECK(keyframe_before(log, 101)->seq == 100);
  CHECK(keyframe_before(log, 250)->seq == 200);
  CHECK(keyframe_before(log, 0) == nullptr);
}

TEST_CASE("command log: the writer refuses a broken chain") {
  CommandLogWriter w("x", 0x10);
  CHECK(w.add(p::Reset{2, 0x10}, 0x11).error().message() ==
        "command log seq 1: seq: expected 1, got 2");
  CHECK(w.add(p::Reset{1, 0x99}, 0x11).error().message() ==
        "command log seq 1: pre_state_hash: expected 0x0000000000000010, got "
        "0x0000000000000099");
  CHECK(w.add(p::SnapshotRequest{}, 0x11).error().message() ==
        "command log seq 1: command: expected a replicated command, got "
        "SNAPSHOT_REQUEST");
  REQUIRE(w.add(p::Reset{1, 0x10}, 0x11).ok());
  CHECK(w.add_keyframe(0x12, Bytes{}).error().message() ==
        "command log seq 1: keyframe hash: expected 0x0000000000000011, got "
        "0x0000000000000012");
}

TEST_CASE("command log: check_chain names the first entry that does not continue the chain") {
  CommandLog log = sample_log(5);
  CHECK(check_chain(log).ok());
  CHECK(check_link(0, 0x1000, log.entries[0].command).ok());
  log.entries[2].post_hash ^= 1;  // entry 3's command no longer follows it
  const imc::base::Error e = check_chain(log).error();
  CHECK(e.context() == "command log entry 3");
  CHECK(e.field() == "pre_state_hash");
  CHECK(e.expected() == p::hex64(log.entries[2].post_hash));
  CHECK(e.got() == p::hex64(log.entries[2].post_hash ^ 1));
  log = sample_log(5);
  log.entries.erase(log.entries.begin() + 1);
  const imc::base::Error gap = check_chain(log).error();
  CHECK(gap.context() == "command log entry 1");
  CHECK(gap.field() == "seq");
  CHECK(gap.expected() == "2");
  CHECK(gap.got() == "3");
}

TEST_CASE("command log: a chunk whose chain does not continue is an error naming the entry") {
  // Written through the raw format: the second command's pre-state hash is not the
  // first one's post-state hash.
  ChunkWriter raw(kCommandLogMagic, kCommandLogVersion);
  Bytes header;
  p::Writer hw(header);
  hw.string("session_name", "x");
  hw.u64("initial_hash", 0x10);
  raw.add(kLogHeaderChunk, header);
  Bytes cmds;
  p::put_u32(cmds, 2);
  for (auto [seq, pre, post] : {std::array<std::uint64_t, 3>{1, 0x10, 0x11}, {2, 0x12, 0x13}}) {
    p::put_u64(cmds, seq);
    p::put_u64(cmds, post);
    const Bytes enc = p::encode(p::Reset{seq, pre});
    p::put_u32(cmds, static_cast<std::uint32_t>(enc.size()));
    cmds.insert(cmds.end(), enc.begin(), enc.end());
  }
  raw.add(kCommandsChunk, cmds);
  const CommandLogRead r = read_command_log(raw.bytes());
  REQUIRE(r.error.has_value());
  const std::size_t second_entry = 4 + 20 + p::encode(p::Reset{1, 0x10}).size();
  CHECK(r.error->message() ==
        "command log chunk 1 payload at offset " + std::to_string(second_entry) +
            ": entry 1 pre_state_hash: expected 0x0000000000000011, got 0x0000000000000012");
  REQUIRE(r.log.entries.size() == 1);
  CHECK(r.log.entries[0].post_hash == 0x11);
}

TEST_CASE("command log: truncation keeps the entries of the intact chunks") {
  const CommandLog log = sample_log(250);
  CommandLogWriter w(log.session_name, log.initial_hash, 64);
  for (const LogEntry& e : log.entries) REQUIRE(w.add(e.command, e.post_hash).ok());
  w.finish();
  Bytes file = w.take_bytes();
  // Chunks: 0 LOGH, 1..4 CMDS (64, 64, 64, 58 entries), 5 END. Cut inside chunk 4.
  std::size_t at = kFileHeaderBytes;
  for (int i = 0; i < 4; ++i) at += kChunkHeaderBytes + p::load_u32(file.data() + at + 8);
  file.resize(at + kChunkHeaderBytes + 2);
  const CommandLogRead r = read_command_log(file);
  REQUIRE(r.error.has_value());
  CHECK(r.error->message() ==
        "command log chunk 4 at offset " + std::to_string(at) + ": truncated body: need " +
            std::to_string(p::load_u32(file.data() + at + 8)) + " bytes for payload, 2 left");
  CHECK(r.log.entries.size() == 192);
  CHECK(r.log.entries.back().post_hash == log.entries[191].post_hash);
}

TEST_CASE("command log: an entry whose command does not decode names the payload offset") {
  auto log_with = [](const Bytes& command) {
    ChunkWriter raw(kCommandLogMagic, kCommandLogVersion);
    Bytes header;
    p::Writer hw(header);
    hw.string("session_name", "x");
    hw.u64("initial_hash", 0x10);
    raw.add(kLogHeaderChunk, header);
    Bytes cmds;
    p::put_u32(cmds, 1);
    p::put_u64(cmds, 1);
    p::put_u64(cmds, 0x11);
    p::put_u32(cmds, static_cast<std::uint32_t>(command.size()));
    cmds.insert(cmds.end(), command.begin(), command.end());  // at 4 + 8 + 8 + 4 = 24
    raw.add(kCommandsChunk, cmds);
    return read_command_log(raw.bytes());
  };
  Bytes bad_category = p::encode(p::Reset{1, 0x10});
  bad_category[0] = 0x7e;
  CommandLogRead r = log_with(bad_category);
  REQUIRE(r.error.has_value());
  CHECK(r.error->message() == "command log chunk 1 payload at offset 24: unknown category 126");
  // Cut short: RESET's pre_state_hash (at 24 + 2 + 8 = 34) lacks its last byte.
  Bytes short_cmd = p::encode(p::Reset{1, 0x10});
  short_cmd.pop_back();
  r = log_with(short_cmd);
  REQUIRE(r.error.has_value());
  CHECK(r.error->message() ==
        "command log chunk 1 payload at offset 34: truncated body: need 8 bytes for command "
        "pre_state_hash, 7 left");
  CHECK(r.log.entries.empty());
}

// ---- The write-ahead log (imc-master's session folder): batches, cuts, continuing ----

namespace {

// The log of `log` as a killed master leaves it: one CMDS chunk per batch of `batch`
// entries, no END. chunk.
Bytes unfinished_log(const CommandLog& log, std::size_t batch) {
  CommandLogWriter w(log.session_name, log.initial_hash);
  (void)w.add_keyframe(log.initial_hash, log.keyframes[0].scene);
  for (std::size_t i = 0; i < log.entries.size(); ++i) {
    REQUIRE(w.add(log.entries[i].command, log.entries[i].post_hash).ok());
    if ((i + 1) % batch == 0) w.flush_commands();
  }
  w.flush_commands();
  return w.take_bytes();
}

std::size_t chunk_start(const Bytes& file, int index) {
  std::size_t at = kFileHeaderBytes;
  for (int i = 0; i < index; ++i) at += kChunkHeaderBytes + p::load_u32(file.data() + at + 8);
  return at;
}

}  // namespace

TEST_CASE("command log: a log without its end chunk is intact (a killed master)") {
  CommandLog log = sample_log(20);
  log.keyframes.resize(1);
  const Bytes file = unfinished_log(log, 3);
  const CommandLogRead r = read_command_log(file);
  REQUIRE(r.error.has_value());
  CHECK_FALSE(r.damaged(file.size()));
  CHECK_FALSE(r.ended);
  CHECK(r.intact_bytes == file.size());
  CHECK(r.intact_entries == 20);
  CHECK(r.intact_chunks == 2 + 7);  // LOGH, SNAP, 7 batches (6 x 3 + 2)
  CHECK(r.log.entries == log.entries);
}

TEST_CASE("command log: a torn tail is cut at the last intact chunk, with file offset") {
  CommandLog log = sample_log(20);
  log.keyframes.resize(1);
  Bytes file = unfinished_log(log, 3);
  const std::size_t last = chunk_start(file, 8);  // the batch of entries 19 and 20
  file.resize(file.size() - 5);                   // a torn write
  const CommandLogRead r = read_command_log(file);
  REQUIRE(r.damaged(file.size()));
  CHECK(r.error->message() ==
        "command log chunk 8 at offset " + std::to_string(last) + ": truncated body: need " +
            std::to_string(p::load_u32(file.data() + last + 8)) + " bytes for payload, " +
            std::to_string(file.size() - last - kChunkHeaderBytes) + " left");
  CHECK(r.intact_bytes == last);
  CHECK(r.intact_chunks == 8);
  CHECK(r.intact_entries == 18);
  CHECK(r.log.entries.size() == 18);
}

TEST_CASE("command log: a corrupt byte in the last chunk names its checksum and offset") {
  CommandLog log = sample_log(9);
  log.keyframes.resize(1);
  Bytes file = unfinished_log(log, 3);
  const std::size_t last = chunk_start(file, 4);
  file[last + kChunkHeaderBytes + 1] ^= 0x40;
  const CommandLogRead r = read_command_log(file);
  REQUIRE(r.damaged(file.size()));
  CHECK(r.error->message().rfind(
            "command log chunk 4 at offset " + std::to_string(last) + ": bad checksum: ", 0) == 0);
  CHECK(r.intact_bytes == last);
  CHECK(r.intact_entries == 6);
}

TEST_CASE("command log: a chain break keeps the records before it; continuing rewrites them") {
  CommandLog log = sample_log(6);
  log.keyframes.resize(1);
  // Batches of 6: chunk 2 holds entries 1..6; entry 5 gets a wrong pre-state hash.
  CommandLog broken = log;
  p::set_check_data(broken.entries[4].command, 5, 0xdead);
  CommandLogWriter w(broken.session_name, broken.initial_hash);
  (void)w.add_keyframe(broken.initial_hash, broken.keyframes[0].scene);
  Bytes file = w.take_bytes();
  Bytes cmds;
  p::put_u32(cmds, 6);
  for (const LogEntry& e : broken.entries) {
    p::put_u64(cmds, e.seq());
    p::put_u64(cmds, e.post_hash);
    const Bytes enc = p::encode(e.command);
    p::put_u32(cmds, static_cast<std::uint32_t>(enc.size()));
    cmds.insert(cmds.end(), enc.begin(), enc.end());
  }
  ChunkWriter tail = ChunkWriter::continuing(2, file.size());
  tail.add(kCommandsChunk, cmds);
  const Bytes t = tail.take_bytes();
  file.insert(file.end(), t.begin(), t.end());
  const CommandLogRead r = read_command_log(file);
  REQUIRE(r.damaged(file.size()));
  CHECK(r.log.entries.size() == 4);  // the intact records of the damaged chunk
  CHECK(r.intact_entries == 0);
  // A continuing writer at the intact end adds them again: nothing before the damage is lost.
  CommandLogWriter c =
      CommandLogWriter::continuing(r.intact_chunks, r.intact_bytes, 0, r.log.initial_hash);
  for (const LogEntry& e : r.log.entries) REQUIRE(c.add(e.command, e.post_hash).ok());
  c.flush_commands();
  Bytes cut(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(r.intact_bytes));
  const Bytes more = c.take_bytes();
  cut.insert(cut.end(), more.begin(), more.end());
  const CommandLogRead again = read_command_log(cut);
  CHECK_FALSE(again.damaged(cut.size()));
  CHECK(again.log.entries.size() == 4);
}

TEST_CASE("command log: continuing a killed log gives the log of one uninterrupted run") {
  CommandLog log = sample_log(30);
  log.keyframes.resize(1);
  CommandLog first = log;
  first.entries.resize(12);
  const Bytes part = unfinished_log(first, 5);
  const CommandLogRead r = read_command_log(part);
  REQUIRE_FALSE(r.damaged(part.size()));
  CommandLogWriter c = CommandLogWriter::continuing(r.intact_chunks, r.intact_bytes,
                                                    r.log.last_seq(), r.log.last_hash());
  for (std::size_t i = 12; i < 30; ++i)
    REQUIRE(c.add(log.entries[i].command, log.entries[i].post_hash).ok());
  c.finish();
  Bytes file = part;
  const Bytes more = c.take_bytes();
  file.insert(file.end(), more.begin(), more.end());
  const CommandLogRead all = read_command_log(file);
  REQUIRE(all.complete());
  CHECK(all.ended);
  CHECK(all.log.entries == log.entries);
  // A continuing writer refuses a command that does not follow its last seq.
  CommandLogWriter bad =
      CommandLogWriter::continuing(r.intact_chunks, r.intact_bytes, 12, r.log.last_hash());
  const auto refused = bad.add(log.entries[20].command, log.entries[20].post_hash);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().message() == "command log seq 13: seq: expected 13, got 21");
}
