// TCP server for many client sessions (the master's replica link, imc-tracksim).
// Moves opaque bytes: received chunks go to a callback with the session id; sends take
// SharedBytes so one encoded frame is queued to every session without a copy. Each
// session's write queue is bounded in bytes; a send past the bound disconnects that
// session at once (a stuck client never stalls the server or the others).
// Threading: not thread-safe. Create, call and destroy on the thread that runs the
// io_context (post() from elsewhere); callbacks run on that thread, possibly inside
// send()/broadcast()/disconnect(). Not on the replicated path.
#pragma once

#include <boost/asio/io_context.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "base/error.h"
#include "protocol/net/shared_bytes.h"

namespace imc::protocol::net {

using SessionId = std::uint64_t;  // 1, 2, 3 ... in accept order; never reused

struct ServerOptions {
  std::size_t write_queue_limit_bytes = 64u << 20;  // queued, unsent bytes per session
  std::size_t max_sessions = 64;                    // further connections are closed at once
  int send_buffer_bytes = 0;                        // SO_SNDBUF per session; 0: the OS default
  std::size_t read_chunk_bytes = 16384;
  bool no_delay = true;  // TCP_NODELAY
};

struct ServerHandlers {
  std::function<void(SessionId, const std::string& peer)> on_accept;
  std::function<void(SessionId, std::span<const std::uint8_t>)> on_data;
  std::function<void(SessionId, const std::string& reason)> on_disconnect;  // once per session
};

class TcpServer {
 public:
  TcpServer(boost::asio::io_context& io, ServerOptions options, ServerHandlers handlers);
  ~TcpServer();  // closes every session (without callbacks) and the listener
  TcpServer(const TcpServer&) = delete;
  TcpServer& operator=(const TcpServer&) = delete;

  // Binds and starts accepting. Port 0 picks a free port (see port()). An error
  // gives the reason ("listen 127.0.0.1:7700: Address already in use").
  base::Status listen(const std::string& address, std::uint16_t port);
  std::uint16_t port() const;

  // Queues `bytes` to one session. False when the session is gone or was just
  // disconnected because the queue would exceed write_queue_limit_bytes.
  bool send(SessionId session, const SharedBytes& bytes);
  // Queues the same buffer to every session; returns how many accepted it.
  std::size_t broadcast(const SharedBytes& bytes);
  // Closes one session; on_disconnect gets `reason`.
  void disconnect(SessionId session, const std::string& reason);
  // Stops accepting and closes every session (on_disconnect: "server closed").
  void close();

  std::size_t session_count() const;
  std::size_t queued_bytes(SessionId session) const;  // 0 when unknown
  std::uint64_t rejected_connections() const;         // over max_sessions

  struct Core;

 private:
  std::shared_ptr<Core> core_;
};

}  // namespace imc::protocol::net
