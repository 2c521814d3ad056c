// The master's hash-chained command log (see command_log.h).
#include "master/command_log.h"

#include "protocol/bytes.h"

namespace imc::master {

void CommandLog::append(protocol::Command command, std::uint64_t post_hash) {
  entries_.push_back(LogEntry{std::move(command), post_hash});
}

std::uint64_t CommandLog::last_seq() const {
  return entries_.empty() ? 0 : protocol::sequence_number(entries_.back().command);
}

std::uint64_t CommandLog::last_hash() const {
  return entries_.empty() ? 0 : entries_.back().post_hash;
}

std::vector<protocol::Command> CommandLog::commands_after(std::uint64_t after_seq) const {
  std::vector<protocol::Command> out;
  for (const LogEntry& e : entries_) {
    if (protocol::sequence_number(e.command) > after_seq) out.push_back(e.command);
  }
  return out;
}

std::optional<std::string> CommandLog::check_chain(std::uint64_t initial_hash) const {
  std::uint64_t previous = initial_hash;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const protocol::Command& c = entries_[i].command;
    std::string where = "entry ";
    where.append(std::to_string(i))
        .append(" (seq ")
        .append(std::to_string(protocol::sequence_number(c)));
    where.append(" ").append(protocol::command_name(c)).append("): ");
    if (protocol::sequence_number(c) != i + 1) {
      return where.append("seq ")
          .append(std::to_string(protocol::sequence_number(c)))
          .append(" != ")
          .append(std::to_string(i + 1));
    }
    if (protocol::pre_state_hash(c) != previous) {
      return where.append("pre_state_hash ")
          .append(protocol::hex64(protocol::pre_state_hash(c)))
          .append(" != previous post_hash ")
          .append(protocol::hex64(previous));
    }
    previous = entries_[i].post_hash;
  }
  return std::nullopt;
}

}  // namespace imc::master
