#include "master/net/client_table.h"

#include <algorithm>

#include "protocol/bytes.h"

namespace imc::master::net {

std::string_view client_state_name(ClientState s) {
  switch (s) {
    case ClientState::inactive:
      return "inactive";
    case ClientState::online:
      return "online";
    case ClientState::offline:
      return "offline";
    case ClientState::diverged:
      return "diverged";
  }
  return "unknown";
}

ClientEntry& ClientTable::add(std::uint32_t client_id, std::string peer) {
  ClientEntry& e = entries_[client_id];
  e = ClientEntry{};
  e.client_id = client_id;
  e.peer = std::move(peer);
  return e;
}

ClientEntry* ClientTable::find(std::uint32_t client_id) {
  const auto it = entries_.find(client_id);
  return it == entries_.end() ? nullptr : &it->second;
}

std::vector<ClientEntry> ClientTable::entries() const {
  std::vector<ClientEntry> out;
  out.reserve(entries_.size());
  for (const auto& [id, e] : entries_) out.push_back(e);
  return out;
}

std::size_t ClientTable::count(ClientState state) const {
  std::size_t n = 0;
  for (const auto& [id, e] : entries_) n += e.state == state ? 1 : 0;
  return n;
}

std::vector<ClientState> ClientTable::replica_states(std::size_t replicas) const {
  std::vector<ClientEntry> all = entries();
  while (all.size() > replicas) {
    auto off = std::find_if(all.begin(), all.end(),
                            [](const ClientEntry& e) { return e.state == ClientState::offline; });
    if (off == all.end()) break;
    all.erase(off);
  }
  std::vector<ClientState> out;
  out.reserve(all.size());
  for (const ClientEntry& e : all) out.push_back(e.state);
  return out;
}

std::vector<std::string> ClientTable::describe() const {
  std::vector<std::string> out;
  for (const auto& [id, e] : entries_) {
    std::string line = "client " + std::to_string(id) + " " + e.peer + " " +
                       std::string(client_state_name(e.state)) +
                       " seq=" + std::to_string(e.applied_seq) +
                       " hash=" + protocol::hex64(e.state_hash);
    if (!e.last_reason.empty()) line += " (" + e.last_reason + ")";
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace imc::master::net
