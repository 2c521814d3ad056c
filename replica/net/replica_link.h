// ReplicaLink: the replica program's session with the master (DESIGN.md §3, §5): connect
// (reconnecting with backoff), HELLO, check WELCOME (a REJECT ends the program with its
// reason), ask for a snapshot on every (re)connect, feed commands to ReplicaCore and
// apply what arrived after each read, send its outbox (DIVERGENCE_REPORT,
// SNAPSHOT_REQUEST) and a STATUS every 100 ms, and stop once SERVER_SHUTDOWN is applied.
// Test-only hooks: corrupt after a seq, stall the loop, send a server-only command.
// One io_context thread. The ReplicaCore's Scene is the replicated state.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "base/error.h"
#include "protocol/handshake.h"
#include "protocol/net/session_key.h"
#include "protocol/sync_buffer.h"
#include "replica/corruption.h"
#include "replica/replica_core.h"

namespace imc::replica::net {

struct ReplicaLinkOptions {
  std::string master_host = "127.0.0.1";
  std::uint16_t master_port = 7000;
  std::string screen = "front";
  std::string eye = "left";
  double exit_after_s = 0.0;  // 0: until SERVER_SHUTDOWN or a signal
  protocol::HandshakePolicy policy{};
  std::optional<CorruptAt> corrupt_at;  // test-only
  double stall_at_s = -1.0;             // test-only: block the loop at this time ...
  double stall_for_s = 0.0;             // ... for this long (the socket is not read)
  bool send_server_only = false;        // test-only: send SERVER_SHUTDOWN after WELCOME, once
  int receive_buffer_bytes = 0;         // SO_RCVBUF; 0: the OS default
  std::string sync_host;                // UDP sync buffer to receive; empty: none
  std::uint16_t sync_port = 0;
  // sync_host a multicast group: joined on this interface (IPv4 address; "": the OS's
  // choice, by its route for 224.0.0.0/4).
  std::string sync_interface;
  // [network] key_file: prove the session key before HELLO (protocol/net/session_key.h);
  // a master that sends no challenge within key_timeout_ms is refused.
  std::optional<protocol::net::SessionKey> session_key;
  int key_timeout_ms = 3000;
  // The program's frame (the window): called every frame_interval_ms on the link's
  // thread, between commands (never during an apply), with the Scene and the newest
  // accepted sync buffer (null before the first); once more with `last` after the loop
  // ended, with the final Scene. Returning false stops the session ("window closed").
  std::function<bool(const Scene&, const protocol::SyncBuffer*, bool last)> on_frame;
  int frame_interval_ms = 16;
  // Called on the link's thread right after each command the core handled, before the
  // next one is applied (the window renders a MESH_SAVED's thumbnail of the mesh as it
  // is at that command). Reads the Scene only.
  std::function<void(const Scene&)> on_applied;
};

struct ReplicaLinkResult {
  std::uint64_t seq = 0;
  std::uint64_t hash = 0;
  ReplicaCounters counters;
  std::uint64_t connections = 0;
  std::uint64_t sync_accepted = 0;
  std::uint64_t sync_rejected = 0;
  bool corrupted = false;
  bool refused = false;  // the master sent REJECT (or a WELCOME we refuse)
  std::string refusal;
  std::string stop_reason;
};

// What imc-replica prints at exit (no newline): "final seq=<N> hash=0x<hex>", the line
// every instance prints (sort -u over the nine leaves one when they ended identical),
// and under --json one object of the counters (docs/live_session.md).
[[nodiscard]] std::string final_line(const ReplicaLinkResult& result);
[[nodiscard]] std::string json_report(const ReplicaLinkResult& result, const std::string& screen,
                                      const std::string& eye);

// Runs the session to its end; an error only when it cannot start (the master's
// address does not resolve, ...). A refusal by the master is a result (refused).
[[nodiscard]] base::Result<ReplicaLinkResult> run_replica_link(const ReplicaLinkOptions& options);

}  // namespace imc::replica::net
