// imc-tracksim --capture: serves a capture's tracking replies (record/lockstep.h) to an
// `imc-master --lockstep`, which asks "GET <tick>" for the next tick it wants: the answer
// is the capture's first reply at that tick or later, its id set to the reply's tick, so
// the master stamps it with the capture's time. Joystick events arrive as the joy0/joy1
// markers of the replies after them. Past the last reply the session is closed (the
// master then ends the session). No clock: as fast as the master asks. One io_context
// thread, like TrackingServer.
#pragma once

#include <boost/asio/io_context.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/error.h"
#include "protocol/net/tcp_server.h"
#include "protocol/tracking.h"
#include "record/lockstep.h"

namespace imc::tracksim::net {

struct CaptureServerStats {
  std::uint64_t requests = 0;
  std::uint64_t replies = 0;
  std::uint64_t bad_requests = 0;
  std::uint64_t sessions = 0;
  std::uint64_t ended = 0;  // sessions closed after the last reply
};

class CaptureServer {
 public:
  CaptureServer(boost::asio::io_context& io, std::vector<record::LockstepReply> replies);
  // Listens (port 0: a free one); the error names the address.
  [[nodiscard]] base::Status start(const std::string& address, std::uint16_t port);
  void close() { server_.close(); }
  std::uint16_t port() const { return server_.port(); }
  const CaptureServerStats& stats() const { return stats_; }

 private:
  void on_data(protocol::net::SessionId id, std::span<const std::uint8_t> bytes);
  void answer(protocol::net::SessionId id, const std::string& line);

  std::vector<record::LockstepReply> replies_;
  std::map<protocol::net::SessionId, protocol::LineReader> readers_;
  CaptureServerStats stats_;
  protocol::net::TcpServer server_;  // last: its callbacks use the members above
};

}  // namespace imc::tracksim::net
