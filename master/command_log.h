// CommandLog: the master's output in order, each command (with its check data) and the
// Scene hash after applying it, so the log is a hash chain (entry i's command carries
// entry i-1's post hash as its pre_state_hash). Owned by MasterCore; single-threaded.
// Not itself replicated, but its commands are exactly the replicated stream.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "protocol/command.h"

namespace imc::master {

struct LogEntry {
  protocol::Command command;
  std::uint64_t post_hash = 0;
  bool operator==(const LogEntry&) const = default;
};

class CommandLog {
 public:
  void append(protocol::Command command, std::uint64_t post_hash);
  [[nodiscard]] std::span<const LogEntry> entries() const { return entries_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] std::uint64_t last_seq() const;
  [[nodiscard]] std::uint64_t last_hash() const;  // 0 before the first entry
  // Entries with seq > after_seq (for a replica that fell behind).
  [[nodiscard]] std::vector<protocol::Command> commands_after(std::uint64_t after_seq) const;
  // nullopt when the chain is consistent (seq 1, 2, 3, ... and each pre_state_hash
  // equal to the previous post_hash, the first's equal to `initial_hash`), else the
  // first break, e.g. "entry 3 (seq 3 ACTION): pre_state_hash 0x... != previous post_hash 0x...".
  [[nodiscard]] std::optional<std::string> check_chain(std::uint64_t initial_hash) const;
  bool operator==(const CommandLog&) const = default;

 private:
  std::vector<LogEntry> entries_;
};

}  // namespace imc::master
