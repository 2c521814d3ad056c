// Broadcaster: the master's replica link (DESIGN.md §3, §5) on TcpServer. Each connection
// must open with HELLO; other applications or protocol versions get REJECT with the
// reason (logged on both sides) and are closed. Replicated commands are encoded once and
// queued to every admitted replica; each queue is bounded (bytes, and time with unsent
// bytes), so a stuck replica is dropped without slowing the others and later rejoins
// through a snapshot. SNAPSHOT_REQUEST is answered from the snapshot provider; STATUS
// and DIVERGENCE_REPORT update the ClientTable and the log; a client that sends a
// server-only command is disconnected with the reason logged. Threading: one io_context
// thread (as TcpServer). Not on the replicated path: it moves bytes the core made.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "base/error.h"
#include "master/net/client_table.h"
#include "protocol/command.h"
#include "protocol/frame.h"
#include "protocol/handshake.h"
#include "protocol/limits.h"
#include "protocol/net/session_key.h"
#include "protocol/net/tcp_server.h"

namespace imc::master::net {

struct BroadcasterOptions {
  protocol::HandshakePolicy policy{};
  protocol::net::ServerOptions server{};  // write_queue_limit_bytes: the per-replica bound
  protocol::FrameOptions frames{};
  protocol::Limits limits{};
  std::chrono::milliseconds stall_timeout{3000};  // unsent bytes this long: the replica is stuck
  // [network] key_file: every connection proves the key (protocol/net/session_key.h)
  // within key_timeout before its first frame is read; nothing is sent to it before.
  std::optional<protocol::net::SessionKey> key;
  std::chrono::milliseconds key_timeout{3000};
};

struct BroadcasterHooks {
  std::function<protocol::Bytes()> snapshot;  // snapshot blob of the master's current Scene
  // The master's post hash after `seq` (nullopt when unknown), to judge STATUS.
  std::function<std::optional<std::uint64_t>(std::uint64_t seq)> hash_at;
  std::function<void(const std::string&)> on_log;  // every event line (also sent to spdlog)
  // The master's last seq: a replica that asks for a snapshot from further on is ahead
  // of the master (a resumed master whose log lost its tail) and is told so loudly.
  std::function<std::uint64_t()> last_seq;
};

struct BroadcasterStats {
  std::uint64_t commands_sent = 0;  // replicated commands broadcast
  std::uint64_t snapshots_sent = 0;
  std::uint64_t divergence_reports = 0;
  std::uint64_t rejected_handshakes = 0;
  std::uint64_t protocol_violations = 0;  // server-only or undecodable input: disconnected
  std::uint64_t dropped_stuck = 0;        // over the queue bound or stalled
  std::uint64_t admitted = 0;
  std::uint64_t refused_keys = 0;  // connections without a valid session key proof
  std::uint64_t tx_bytes = 0;      // queued to replicas (commands, snapshots, replies)
  std::uint64_t rx_bytes = 0;      // received from replicas (HELLO, STATUS, reports)
};

class Broadcaster {
 public:
  Broadcaster(boost::asio::io_context& io, BroadcasterOptions options, BroadcasterHooks hooks);
  Broadcaster(const Broadcaster&) = delete;
  Broadcaster& operator=(const Broadcaster&) = delete;

  // Binds and starts accepting; the error gives the reason ("listen 127.0.0.1:7000: ...").
  [[nodiscard]] base::Status listen(const std::string& host, std::uint16_t port);
  [[nodiscard]] std::uint16_t port() const { return server_.port(); }

  // Queues one command (normally replicated, already applied by the master) to every
  // admitted replica.
  void send(const protocol::Command& command);
  // Bytes still waiting in the admitted replicas' queues (0: all handed to the OS).
  [[nodiscard]] std::size_t queued_bytes() const;
  void close();

  [[nodiscard]] const ClientTable& clients() const { return table_; }
  [[nodiscard]] const BroadcasterStats& stats() const { return stats_; }
  [[nodiscard]] std::size_t admitted_count() const;

 private:
  struct Session {
    protocol::FrameDecoder decoder;
    bool admitted = false;
    bool closing = false;  // REJECT or violation sent; ignore input, close once flushed
    std::optional<std::chrono::steady_clock::time_point> unsent_since;
    std::optional<protocol::net::KeyServer> key;  // until the session key is proven
    std::chrono::steady_clock::time_point accepted_at{};
  };
  void refuse_key(protocol::net::SessionId id, const std::string& why);
  void on_accept(protocol::net::SessionId id, const std::string& peer);
  void on_data(protocol::net::SessionId id, std::span<const std::uint8_t> bytes);
  void on_disconnect(protocol::net::SessionId id, const std::string& reason);
  void handle(protocol::net::SessionId id, Session& s, protocol::Command& command);
  void send_to(protocol::net::SessionId id, const protocol::Command& command);
  void close_after_flush(protocol::net::SessionId id, const std::string& reason);
  void watch();
  void linger();
  void log(const std::string& line, bool warn = false);

  BroadcasterOptions options_;
  BroadcasterHooks hooks_;
  ClientTable table_;
  BroadcasterStats stats_;
  std::map<protocol::net::SessionId, Session> sessions_;
  struct Linger {
    std::string reason;
    int polls = 0;
  };
  std::map<protocol::net::SessionId, Linger> lingering_;
  boost::asio::steady_timer watch_timer_;
  boost::asio::steady_timer linger_timer_;
  protocol::net::TcpServer server_;  // last: its callbacks use the members above
};

}  // namespace imc::master::net
