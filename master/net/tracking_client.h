// TrackingClient: the master's link to the tracking server (DESIGN.md §6). It ticks at
// the tracking rate (50 Hz by default) on the io_context, sends "GET <id>" once per tick
// and hands each matching, well-formed reply to on_reply stamped with the tick time of
// its request (microseconds since start(), the timestamp of the InputFrame made from it).
// While a request is unanswered no other is sent; after timeout_periods ticks it is a
// timeout (reported, then a new request goes out); malformed or stale replies
// are logged and dropped (the master keeps the last good pose). Reconnects with backoff.
// Threading: one io_context thread, like TcpClient. Not on the replicated path.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "base/error.h"
#include "protocol/net/clock.h"
#include "protocol/net/tcp_client.h"
#include "protocol/tracking.h"

namespace imc::master::net {

struct TrackingClientOptions {
  double rate_hz = 50.0;
  std::uint32_t timeout_periods = 3;  // a reply later than this many ticks is a timeout
  protocol::net::BackoffPolicy backoff{};
  protocol::TrackingLimits limits{};
  // Lockstep (imc-replay run --processes, against imc-tracksim --capture): no timer and
  // no timeouts; "GET <tick>" asks for the next tick wanted, the reply's id names the
  // tick it answers (a later one when the capture has none in between), its frame is
  // stamped tick x period, and the next request goes out at once. The server closing
  // the connection ends the session (set_on_end); there is no reconnect.
  bool lockstep = false;
};

struct TrackingClientStats {
  std::uint64_t ticks = 0;
  std::uint64_t requests = 0;
  std::uint64_t replies = 0;        // well-formed, matching replies handed on
  std::uint64_t malformed = 0;      // refused by parse_reply (or overlong)
  std::uint64_t stale = 0;          // id did not match the outstanding request
  std::uint64_t timeouts = 0;       // requests unanswered for timeout_periods ticks
  std::uint64_t late_ticks = 0;     // ticks that sent nothing because a reply was still due
  std::uint64_t skipped_ticks = 0;  // ticks missed because the loop ran late
  std::uint64_t connections = 0;
};

struct TrackingClientHandlers {
  // One reply: the tick time of its request, the raw line (with '\n'), the parsed frame.
  std::function<void(std::uint64_t tick_us, const std::string& line,
                     const protocol::TrackingFrame&)>
      on_reply;
  std::function<void(std::uint64_t tick_us)> on_timeout;
  // Human-readable events (connects, disconnects, malformed replies).
  std::function<void(const std::string&)> on_log;
};

class TrackingClient {
 public:
  TrackingClient(boost::asio::io_context& io, const protocol::net::Clock& clock,
                 TrackingClientOptions options, TrackingClientHandlers handlers);
  TrackingClient(const TrackingClient&) = delete;
  TrackingClient& operator=(const TrackingClient&) = delete;

  // Connects (numeric host or "localhost") and starts ticking; time zero is now.
  // The error gives the reason (an address that does not parse, a socket error).
  [[nodiscard]] base::Status start(const std::string& host, std::uint16_t port);
  void stop();
  // Lockstep only: called once when the server closed the connection (its input ended).
  void set_on_end(std::function<void()> on_end) { on_end_ = std::move(on_end); }

  [[nodiscard]] const TrackingClientStats& stats() const { return stats_; }
  [[nodiscard]] bool is_connected() const { return client_.is_connected(); }
  [[nodiscard]] std::uint64_t period_us() const { return period_us_; }

 private:
  void schedule();
  void tick();
  void on_data(std::span<const std::uint8_t> bytes);
  void send_lockstep(std::uint64_t tick);
  void log(const std::string& line) const {
    if (handlers_.on_log) handlers_.on_log(line);
  }

  const protocol::net::Clock& clock_;
  TrackingClientOptions options_;
  TrackingClientHandlers handlers_;
  std::function<void()> on_end_;
  std::uint64_t period_us_ = 20000;
  boost::asio::steady_timer timer_;
  std::chrono::nanoseconds start_{0};
  std::uint64_t tick_index_ = 0;
  bool running_ = false;
  std::optional<std::uint32_t> outstanding_id_;
  std::uint64_t outstanding_tick_us_ = 0;
  std::uint64_t outstanding_tick_index_ = 0;
  protocol::LineReader reader_;
  TrackingClientStats stats_;
  protocol::net::TcpClient client_;  // last: its callbacks use the members above
};

}  // namespace imc::master::net
