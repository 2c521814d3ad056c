#include "tracksim/net/serve.h"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <csignal>
#include <utility>

#include "protocol/net/clock.h"
#include "protocol/net/tracking_server.h"
#include "record/capture.h"
#include "record/file_io.h"
#include "record/lockstep.h"
#include "tracksim/net/capture_server.h"
#include "tracksim/net/dtrack_sender.h"

namespace imc::tracksim::net {

namespace {

// Runs `io` until SIGINT/SIGTERM or `exit_after_s` (> 0) calls `shutdown(why)`, which
// must close what keeps `io` busy.
template <class Shutdown>
void run_until_stopped(boost::asio::io_context& io, double exit_after_s, Shutdown& shutdown) {
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (!ec) shutdown(signal == SIGINT ? "SIGINT" : "SIGTERM");
  });
  boost::asio::steady_timer exit_timer(io);
  if (exit_after_s > 0.0) {
    exit_timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(exit_after_s)));
    exit_timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) shutdown("--exit-after");
    });
  }
  io.run();
}

}  // namespace

base::Status serve_motion(const ServeOptions& o, const Motion& motion, const std::string& name,
                          bool from_first_request) {
  boost::asio::io_context io;
  protocol::net::SteadyClock clock;
  const double length_s = motion.length_s;
  protocol::net::TrackingServer server(
      io, clock, served_motion(motion.source, length_s, from_first_request, [length_s] {
        // Scripts (tests/e2e) wait on this line.
        spdlog::info("imc-tracksim: the motion's end ({:.2f} s) served", length_s);
      }));
  if (auto started = server.start(o.bind, o.port); !started) return started;
  if (o.on_listening) o.on_listening(o.bind, server.port());
  spdlog::info("imc-tracksim: serving {} ({} s of motion)", name, length_s);
  auto shutdown = [&](const char* why) {
    spdlog::info("imc-tracksim: {}: {} requests, {} replies, {} skipped, {} bad", why,
                 server.stats().requests, server.stats().replies, server.stats().skipped,
                 server.stats().bad_requests);
    server.close();
    io.stop();
  };
  run_until_stopped(io, o.exit_after_s, shutdown);
  return base::Ok{};
}

base::Status serve_capture(const ServeOptions& o, const std::string& capture_path) {
  auto bytes = record::read_file(capture_path);
  if (!bytes) return std::move(bytes).error();
  const auto read = record::read_capture(bytes.value());
  if (!read.has_header) return base::Error(*read.error).within(capture_path);
  if (read.error) {
    spdlog::warn("imc-tracksim: {}: {} (serving the {} events before it)", capture_path,
                 read.error->message(), read.capture.events.size());
  }
  auto replies = record::lockstep_replies(read.capture);
  if (!replies) return std::move(replies).error().within(capture_path);
  const std::size_t count = replies.value().size();
  boost::asio::io_context io;
  CaptureServer server(io, std::move(replies.value()));
  if (auto started = server.start(o.bind, o.port); !started) return started;
  if (o.on_listening) o.on_listening(o.bind, server.port());
  spdlog::info("imc-tracksim: serving {} ({} replies, lockstep)", capture_path, count);
  auto shutdown = [&](const char* why) {
    spdlog::info("imc-tracksim: {}: {} requests, {} replies, {} bad, {} sessions ended", why,
                 server.stats().requests, server.stats().replies, server.stats().bad_requests,
                 server.stats().ended);
    server.close();
    io.stop();
  };
  run_until_stopped(io, o.exit_after_s, shutdown);
  return base::Ok{};
}

base::Status serve_dtrack(const DtrackServeOptions& o, const Motion& motion,
                          const std::string& name) {
  boost::asio::io_context io;
  protocol::net::SteadyClock clock;
  const double length_s = motion.length_s;
  DtrackSenderOptions so;
  so.host = o.host;
  so.port = o.port;
  so.stream = o.stream;
  so.udp = o.udp;
  DtrackSender sender(
      io, clock,
      served_motion(motion.source, length_s, false,
                    [length_s] {
                      // Scripts (tests/e2e) wait on this line.
                      spdlog::info("imc-tracksim: the motion's end ({:.2f} s) served", length_s);
                    }),
      so);
  if (auto started = sender.start(); !started) return started;
  if (o.on_sending) o.on_sending(o.host, o.port);
  spdlog::info("imc-tracksim: sending {} as DTrack frames at {} Hz ({} s of motion)", name,
               o.stream.frame_rate_hz, length_s);
  auto shutdown = [&](const char* why) {
    const auto s = sender.stats();
    spdlog::info(
        "imc-tracksim: {}: {} ticks, {} datagrams, {} dropped, {} duplicated, {} reordered, {} "
        "late ticks, {} send errors",
        why, s.stream.ticks, s.stream.datagrams, s.stream.dropped, s.stream.duplicated,
        s.stream.reordered, s.late_ticks, s.send_errors);
    sender.close();
    io.stop();
  };
  run_until_stopped(io, o.exit_after_s, shutdown);
  return base::Ok{};
}

}  // namespace imc::tracksim::net
