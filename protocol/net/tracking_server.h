// The tracking server side of the ASCII protocol (DESIGN.md §6) over TcpServer: each
// "GET [id]" line is answered with the frame a FrameSource gives for the current time
// (seconds since start(), read from the injected Clock), the request's id copied in.
// Used by imc-tracksim; tests drive it with a ManualClock. Threading: as TcpServer
// (one io_context thread). Not on the replicated path.
#pragma once

#include <boost/asio/io_context.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "protocol/net/clock.h"
#include "protocol/net/tcp_server.h"
#include "protocol/tracking.h"

namespace imc::protocol::net {

using FrameSource = SampleSource;  // protocol/tracking.h

struct TrackingServerStats {
  std::uint64_t requests = 0;  // well-formed GET lines
  std::uint64_t replies = 0;
  std::uint64_t skipped = 0;       // requests left unanswered (simulated dropouts)
  std::uint64_t bad_requests = 0;  // malformed or overlong lines, logged and ignored
  std::uint64_t sessions = 0;      // accepted so far
};

// Defaults for a tracking server: a client that stops reading its replies is dropped
// after 1 MiB (a few thousand replies) instead of the command stream's 64 MiB.
inline ServerOptions tracking_server_options() {
  ServerOptions o;
  o.write_queue_limit_bytes = 1u << 20;
  o.read_chunk_bytes = 4096;
  return o;
}

class TrackingServer {
 public:
  TrackingServer(boost::asio::io_context& io, const Clock& clock, FrameSource source,
                 ServerOptions options = tracking_server_options());

  // Listens and sets time zero to now.
  base::Status start(const std::string& address, std::uint16_t port);
  void close() { server_.close(); }
  std::uint16_t port() const { return server_.port(); }
  const TrackingServerStats& stats() const { return stats_; }
  std::size_t session_count() const { return server_.session_count(); }

 private:
  void on_data(SessionId id, std::span<const std::uint8_t> bytes);
  void answer(SessionId id, const std::string& line);

  const Clock& clock_;
  FrameSource source_;
  std::chrono::nanoseconds start_{0};
  std::map<SessionId, LineReader> readers_;
  TrackingServerStats stats_;
  TcpServer server_;  // last: its callbacks use the members above
};

}  // namespace imc::protocol::net
