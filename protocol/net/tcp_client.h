// TCP client that stays connected: it connects, and after a failed attempt or a lost
// connection retries after backoff_delay(policy, attempt) until stopped (the replica's
// link to the master, the master's link to the tracking server). Moves opaque bytes
// like TcpServer; its write queue is bounded too (past the bound: disconnect, retry).
// Threading: not thread-safe; create, call and destroy on the io_context's thread.
// Callbacks run on that thread. Not on the replicated path.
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
#include "protocol/net/backoff.h"
#include "protocol/net/shared_bytes.h"

namespace imc::protocol::net {

struct ClientOptions {
  BackoffPolicy backoff;
  std::size_t write_queue_limit_bytes = 1u << 20;
  int receive_buffer_bytes = 0;  // SO_RCVBUF, set before each connect(); 0: the OS default
  std::size_t read_chunk_bytes = 16384;
  bool no_delay = true;
};

struct ClientHandlers {
  std::function<void()> on_connect;
  std::function<void(std::span<const std::uint8_t>)> on_data;
  // A connection ended (or an attempt failed); `retry_in_ms` is the delay before the next
  // attempt, or -1 after stop().
  std::function<void(const std::string& reason, std::int64_t retry_in_ms)> on_disconnect;
};

class TcpClient {
 public:
  TcpClient(boost::asio::io_context& io, ClientOptions options, ClientHandlers handlers);
  ~TcpClient();  // stop() without callbacks
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;

  // Starts connecting to address:port (numeric, or "localhost"); retries until stop().
  base::Status start(const std::string& address, std::uint16_t port);
  void stop();

  // Queues bytes on the live connection; false when not connected or past the limit.
  bool send(const SharedBytes& bytes);
  bool is_connected() const;
  std::uint32_t failed_attempts() const;  // since the last successful connect
  std::uint64_t connections() const;      // successful connects so far

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace imc::protocol::net
