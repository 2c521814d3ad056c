// ClientTable: what the master knows of each replica connection (thesis §3.6.2.3 client
// list): its handshake, state (inactive before WELCOME, online, diverged after a report
// or a STATUS hash that differs from the master's, offline once disconnected), the last
// STATUS and counters. Owned by the Broadcaster; single-threaded; plain values.
// Not on the replicated path.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace imc::master::net {

enum class ClientState : std::uint8_t { inactive, online, offline, diverged };
[[nodiscard]] std::string_view client_state_name(ClientState s);

struct ClientEntry {
  std::uint32_t client_id = 0;  // = the server's session id, never reused
  std::string peer;             // "127.0.0.1:53122"
  std::string build_id;         // from HELLO
  ClientState state = ClientState::inactive;
  std::uint64_t applied_seq = 0;  // last STATUS
  std::uint64_t state_hash = 0;
  std::uint64_t divergence_reports = 0;
  std::uint64_t snapshots_sent = 0;
  std::string last_reason;  // why it went offline (or the last divergence)
};

class ClientTable {
 public:
  ClientEntry& add(std::uint32_t client_id, std::string peer);
  [[nodiscard]] ClientEntry* find(std::uint32_t client_id);
  [[nodiscard]] std::vector<ClientEntry> entries() const;  // by client id
  [[nodiscard]] std::size_t count(ClientState state) const;
  // "client 3 127.0.0.1:5312 online seq=812 hash=0x..." per entry, for logs and the GUI.
  [[nodiscard]] std::vector<std::string> describe() const;
  // One state per replica for the GUI's lights: the entries by client id, less the
  // offline ones that a rejoin replaced (a replica that comes back gets a new client
  // id), oldest first, until there are no more than `replicas`.
  [[nodiscard]] std::vector<ClientState> replica_states(std::size_t replicas) const;

 private:
  std::map<std::uint32_t, ClientEntry> entries_;  // ordered: stable listing
};

}  // namespace imc::master::net
