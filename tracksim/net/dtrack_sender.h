// imc-tracksim --dtrack: sends the motion as ART DTrack datagrams (tracksim/dtrack_stream.h)
// over UDP to a host or a multicast group, one per frame at the frame rate, ticking on
// the injected clock: tick k is due at start + k / rate; a late loop sends the latest
// due tick and counts the ones it skipped (the master sees them as lost frames).
// Nothing is asked for and nothing is answered: DTrack's output is one-way.
// Threading: one io_context thread. Not on the replicated path.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <string>

#include "base/error.h"
#include "protocol/net/clock.h"
#include "protocol/net/udp.h"
#include "protocol/tracking.h"
#include "tracksim/dtrack_stream.h"

namespace imc::tracksim::net {

struct DtrackSenderOptions {
  std::string host = "127.0.0.1";  // a host, or a multicast group
  std::uint16_t port = 5000;
  DtrackStreamOptions stream;
  protocol::net::UdpSenderOptions udp;  // multicast TTL, loopback, interface
};

struct DtrackSenderStats {
  DtrackStreamStats stream;
  std::uint64_t late_ticks = 0;  // ticks skipped because the loop ran late
  std::uint64_t send_errors = 0;
};

class DtrackSender {
 public:
  DtrackSender(boost::asio::io_context& io, const protocol::net::Clock& clock,
               protocol::SampleSource source, DtrackSenderOptions options);
  DtrackSender(const DtrackSender&) = delete;
  DtrackSender& operator=(const DtrackSender&) = delete;

  // Opens the socket, sets time zero to now and sends tick 0 at once.
  base::Status start();
  void close();
  [[nodiscard]] DtrackSenderStats stats() const;

 private:
  void tick();
  void schedule();

  const protocol::net::Clock& clock_;
  protocol::SampleSource source_;
  DtrackSenderOptions options_;
  DtrackStream stream_;
  std::chrono::nanoseconds start_{0};
  std::uint64_t next_tick_ = 0;
  std::uint64_t late_ticks_ = 0;
  bool running_ = false;
  boost::asio::steady_timer timer_;
  protocol::net::UdpSender socket_;
};

}  // namespace imc::tracksim::net
