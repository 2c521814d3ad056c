#include "tracksim/cli/dtrack_run.h"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>

#include "protocol/net/clock.h"
#include "tracksim/net/dtrack_sender.h"

namespace imc::tracksim::cli {

void add_dtrack_options(CLI::App& cli, DtrackFlags& flags) {
  auto* group = cli.add_option_group("dtrack", "ART DTrack output (docs/dtrack.md)");
  auto* target = group->add_option(
      "--dtrack", flags.target,
      "send the motion as ART DTrack datagrams to UDP HOST:PORT (a host or a multicast "
      "group) at [tracking.dtrack] frame_rate_hz (or --rate), instead of serving TCP");
  for (const char* other :
       {"--dump", "--window", "--capture", "--port", "--bind", "--from-first-request"}) {
    target->excludes(cli.get_option(other));
  }
  group
      ->add_option("--dtrack-duplicate", flags.duplicate_ppm,
                   "with --dtrack: send this many datagrams per million twice")
      ->check(CLI::Range(0, 1000000))
      ->needs(target);
  group
      ->add_option("--dtrack-reorder", flags.reorder_ppm,
                   "with --dtrack: hold this many datagrams per million back behind the next")
      ->check(CLI::Range(0, 1000000))
      ->needs(target);
  group->add_option("--dtrack-seed", flags.seed, "with --dtrack: the seed of those faults")
      ->needs(target);
  group
      ->add_option("--dtrack-first-frame", flags.first_frame,
                   "with --dtrack: the frame counter of the first datagram (default 0)")
      ->needs(target);
}

int run_dtrack(const DtrackFlags& flags, const config::Config& config,
               protocol::SampleSource motion, double length_s, double exit_after_s,
               double rate_hz) {
  auto die = [](const std::string& why, int code) {
    std::fprintf(stderr, "imc-tracksim: %s\n", why.c_str());
    return code;
  };
  const auto target = config::parse_endpoint(flags.target);
  if (!target) return die("--dtrack: expected HOST:PORT, got '" + flags.target + "'", 2);
  const double rate = rate_hz > 0.0 ? rate_hz : config.dtrack.frame_rate_hz;
  if (rate != std::floor(rate) || rate < 1.0 || rate > 1000.0)
    return die("--rate: DTrack's frame rate must be whole Hz 1..1000, got " + std::to_string(rate),
               2);
  const config::DtrackConfig& c = config.dtrack;
  net::DtrackSenderOptions o;
  o.host = target->host;
  o.port = target->port;
  o.stream.frame_rate_hz = static_cast<std::uint32_t>(rate);
  o.stream.first_frame = flags.first_frame;
  o.stream.faults = {flags.duplicate_ppm, flags.reorder_ppm, flags.seed};
  o.stream.mapping.rotation = c.rotation;
  o.stream.mapping.translation_m = c.translation_m;
  o.stream.mapping.head_body = c.head_body;
  o.stream.mapping.wand_flystick = c.wand_flystick;
  o.stream.mapping.buttons = {c.buttons.trigger, c.buttons.pull_out, c.buttons.cursor_up,
                              c.buttons.push_in, c.buttons.cursor_down};
  o.stream.mapping.cursor_axis = c.cursor_axis;
  o.udp.multicast_interface = c.multicast_interface;

  boost::asio::io_context io;
  protocol::net::SteadyClock clock;
  net::DtrackSender sender(io, clock, std::move(motion), o);
  if (auto started = sender.start(); !started) return die(started.error().message(), 1);
  std::printf("imc-tracksim: dtrack to %s:%u\n", o.host.c_str(), static_cast<unsigned>(o.port));
  std::fflush(stdout);
  spdlog::info("imc-tracksim: sending DTrack frames at {} Hz ({} s of motion)", rate, length_s);

  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  boost::asio::steady_timer exit_timer(io);
  auto shutdown = [&](const char* why) {
    const auto s = sender.stats();
    spdlog::info(
        "imc-tracksim: {}: {} ticks, {} datagrams, {} dropped, {} duplicated, {} reordered, {} "
        "late ticks, {} send errors",
        why, s.stream.ticks, s.stream.datagrams, s.stream.dropped, s.stream.duplicated,
        s.stream.reordered, s.late_ticks, s.send_errors);
    sender.close();
    signals.cancel();
    exit_timer.cancel();
  };
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (!ec) shutdown(signal == SIGINT ? "SIGINT" : "SIGTERM");
  });
  if (exit_after_s > 0.0) {
    exit_timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(exit_after_s)));
    exit_timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) shutdown("--exit-after");
    });
  }
  io.run();
  return 0;
}

}  // namespace imc::tracksim::cli
