// Command logs (docs/command_log_format.md): the master's output as a hash chain —
// every replicated command with its sequence number and the post-apply state hash —
// plus keyframes (seq, hash, canonical Scene bytes) so a replay can start at any
// point: restore the last keyframe at or before it and apply the commands after it.
// The reader checks the chain (consecutive seqs; each command's pre-state hash equals
// the previous post-state hash; keyframes agree). Plain values, no I/O, single-threaded.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "protocol/command.h"
#include "record/chunk_file.h"

namespace imc::record {

inline constexpr Magic kCommandLogMagic = {'I', 'M', 'C', '-', 'C', 'L', 'O', 'G'};
inline constexpr std::uint32_t kCommandLogVersion = 1;
inline constexpr std::uint32_t kLogHeaderChunk = chunk_type("LOGH");
inline constexpr std::uint32_t kCommandsChunk = chunk_type("CMDS");
inline constexpr std::uint32_t kKeyframeChunk = chunk_type("SNAP");

// One link of the chain: a replicated command (it carries its seq and the pre-state
// hash at fixed offsets) and the Scene hash after applying it. The master's log, the
// file and every replay hold these.
struct LogEntry {
  protocol::Command command;
  std::uint64_t post_hash = 0;  // Scene hash after applying the command
  [[nodiscard]] std::uint64_t seq() const { return protocol::sequence_number(command); }
  bool operator==(const LogEntry&) const = default;
};

// The chain rule, checked only here (the master's log, the writer, the reader): the
// command after one with seq `last_seq` (0: none yet) that left the Scene at
// `last_hash` carries seq last_seq + 1 and pre-state hash last_hash. The error is a
// bad_value naming the field ("seq", "pre_state_hash"); callers add where it was.
[[nodiscard]] base::Status check_link(std::uint64_t last_seq, std::uint64_t last_hash,
                                      const protocol::Command& next);

struct Keyframe {
  std::uint64_t seq = 0;   // the state after command `seq` (0 = the initial scene)
  std::uint64_t hash = 0;  // its Scene hash
  Bytes scene;             // canonical Scene bytes
  bool operator==(const Keyframe&) const = default;
};

// A whole command log: what MasterCore keeps as it runs and what the file holds.
struct CommandLog {
  std::string session_name;
  std::uint64_t initial_hash = 0;   // Scene hash before seq 1
  std::vector<LogEntry> entries;    // seq 1, 2, 3, ...
  std::vector<Keyframe> keyframes;  // increasing seq; the first is seq 0 (files only)
  void append(protocol::Command command, std::uint64_t post_hash) {
    entries.push_back(LogEntry{std::move(command), post_hash});
  }
  [[nodiscard]] std::uint64_t last_seq() const {
    return entries.empty() ? 0 : entries.back().seq();
  }
  // initial_hash before the first entry
  [[nodiscard]] std::uint64_t last_hash() const {
    return entries.empty() ? initial_hash : entries.back().post_hash;
  }
  bool operator==(const CommandLog&) const = default;
};

// check_link over every entry from initial_hash on; the error's context names the
// entry: "command log entry 3".
[[nodiscard]] base::Status check_chain(const CommandLog& log);

class CommandLogWriter {
 public:
  explicit CommandLogWriter(std::string session_name, std::uint64_t initial_hash,
                            std::uint32_t commands_per_chunk = 64);
  // Continues the intact chunks of a log file (CommandLogRead::intact_chunks and
  // intact_bytes): the next add() follows seq `last_seq` with state `last_hash` (those
  // of entry intact_entries); the bytes written from here on go at byte `bytes` of
  // the file (imc-master --resume adds the intact records of a damaged last chunk
  // again, so nothing before the damage is lost).
  [[nodiscard]] static CommandLogWriter continuing(std::uint32_t chunks, std::uint64_t bytes,
                                                   std::uint64_t last_seq, std::uint64_t last_hash,
                                                   std::uint32_t commands_per_chunk = 64);
  // Fails, recording nothing, unless seq is the next one and the command's own seq
  // and pre-state hash continue the chain.
  base::Status add(const protocol::Command& command, std::uint64_t post_hash);
  // A keyframe of the state after the last added command.
  base::Status add_keyframe(std::uint64_t hash, std::span<const std::uint8_t> scene);
  void finish();
  // Writes the commands added since the last chunk as one chunk now (the write-ahead
  // log ends each tick's batch so: its commands are in the file before they are sent).
  void flush_commands() { commands_.flush(chunks_); }
  [[nodiscard]] const Bytes& bytes() const { return chunks_.bytes(); }
  Bytes take_bytes() { return chunks_.take_bytes(); }
  [[nodiscard]] std::uint64_t last_seq() const { return last_seq_; }
  [[nodiscard]] std::uint64_t last_hash() const { return last_hash_; }

 private:
  CommandLogWriter(ChunkWriter chunks, std::uint32_t commands_per_chunk, std::uint64_t last_seq,
                   std::uint64_t last_hash);
  ChunkWriter chunks_;
  CountedBatch commands_;
  std::uint64_t last_seq_ = 0;
  std::uint64_t last_hash_;
  bool finished_ = false;
};

[[nodiscard]] Bytes encode_command_log(const CommandLog& log);

struct CommandLogRead {
  CommandLog log;  // the entries and keyframes of the intact chunks only
  bool has_header = false;
  bool ended = false;  // the END. chunk was read (a log its master finished)
  // The prefix a continuing writer keeps: the chunks before the END. chunk read without
  // a fault, the bytes they end at and the entries they hold (log.entries may hold
  // more: the intact records of the chunk that failed half-way). A log cut at a chunk
  // boundary (a master killed between two writes) has no damage; a torn or corrupt
  // tail is cut at intact_bytes.
  std::uint32_t intact_chunks = 0;
  std::uint64_t intact_bytes = 0;
  std::size_t intact_entries = 0;
  std::optional<base::Error> error;
  [[nodiscard]] bool complete() const { return !error.has_value(); }
  // The error, unless it is only the missing END. chunk at the intact end of the file.
  [[nodiscard]] bool damaged(std::uint64_t file_size) const {
    return error && !(intact_bytes == file_size && has_header && !ended);
  }
};
[[nodiscard]] CommandLogRead read_command_log(std::span<const std::uint8_t> file);

// The keyframe to start a replay of command `seq` from: the last one with seq < `seq`
// (nullptr when there is none).
[[nodiscard]] const Keyframe* keyframe_before(const CommandLog& log, std::uint64_t seq);

}  // namespace imc::record
