// imc-tracksim: a tracking server speaking the ASCII protocol (DESIGN.md §6) to any
// number of clients, playing a motion script (docs/tracksim_script.md; the bundled
// default when none is given) or a recorded stream. `--dump` prints the replies it
// would send at each tick instead of serving. `--window` (builds with render/) shows
// the room and drives the glasses and the joystick from the keyboard
// (tracksim/gui/window.h), recording the motion as a script on request.
// One io_context thread; SIGINT/SIGTERM and --exit-after end it cleanly (exit code 0).
#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "app/program.h"
#include "protocol/net/clock.h"
#include "protocol/net/tracking_server.h"
#include "tracksim/recording.h"
#include "tracksim/script.h"
#if IMC_WITH_RENDER
#include "tracksim/gui/window.h"
#endif
#include "record/capture.h"
#include "record/file_io.h"
#include "tracksim/cli/dtrack_run.h"
#include "tracksim/net/capture_server.h"

namespace {

// The bundled default script, compiled in (tracksim/scripts/default.track).
constexpr const char* kDefaultScript =
#include "default_track.inc"
    ;

constexpr std::size_t kMaxInputBytes = 64u << 20;

std::optional<std::string> read_file(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return std::nullopt;
  }
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputBytes) {
      error = path + ": larger than " + std::to_string(kMaxInputBytes) + " bytes";
      return std::nullopt;
    }
  }
  return text;
}

struct Options {
  imc::app::CommonOptions common;
  int port = -1;  // -1: the configuration's tracking port
  std::string bind;
  std::string script_path;
  std::string recording_path;
  std::string capture_path;
  double exit_after_s = 0.0;
  bool dump = false;
  double rate_hz = 0.0;  // 0: the configuration's rate
  double duration_s = -1.0;
  bool window = false;
  std::string record_script_path;
  double record_interval_s = 0.1;
  std::string screenshot_path;
  std::string window_size = "1280x600";
  bool from_first_request = false;
};

// The served motion: time 0 is when the server started listening, or with
// --from-first-request the first request's time (the master's first GET), so that a
// master slow to start (a window under llvmpipe on a loaded machine) still gets the
// motion from its beginning. Logs once when the motion's end has been served: scripts
// (tests/e2e) wait on that line.
imc::protocol::SampleSource served_motion(imc::protocol::SampleSource motion, double length_s,
                                          bool from_first_request) {
  struct State {
    bool started = false;
    double t0 = 0.0;
    bool ended = false;
  };
  auto state = std::make_shared<State>();
  return [motion = std::move(motion), state, length_s, from_first_request](double t) {
    if (!state->started) {
      state->started = true;
      state->t0 = from_first_request ? t : 0.0;
    }
    const double local = t - state->t0;
    if (!state->ended && local >= length_s) {
      state->ended = true;
      spdlog::info("imc-tracksim: the motion's end ({:.2f} s) served", length_s);
    }
    return motion(local);
  };
}

#if IMC_WITH_RENDER
// "WIDTHxHEIGHT", each 64..8192.
bool parse_size(const std::string& text, int& width, int& height) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  try {
    std::size_t used = 0;
    width = std::stoi(text.substr(0, x), &used);
    if (used != x) return false;
    height = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return width >= 64 && width <= 8192 && height >= 64 && height <= 8192;
}
#endif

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

// --capture: the lockstep playback of a capture (tracksim/net/capture_server.h).
int serve_capture(const Options& o, const imc::config::Config& config) {
  auto die = [](const std::string& why) {
    std::fprintf(stderr, "imc-tracksim: %s\n", why.c_str());
    return 2;
  };
  auto bytes = imc::record::read_file(o.capture_path);
  if (!bytes) return die(bytes.error().message());
  const auto read = imc::record::read_capture(bytes.value());
  if (!read.has_header) return die(o.capture_path + ": " + read.error->message());
  if (read.error) {
    spdlog::warn("imc-tracksim: {}: {} (serving the {} events before it)", o.capture_path,
                 read.error->message(), read.capture.events.size());
  }
  auto replies = imc::record::lockstep_replies(read.capture);
  if (!replies) return die(o.capture_path + ": " + replies.error().message());
  const std::size_t count = replies.value().size();
  boost::asio::io_context io;
  imc::tracksim::net::CaptureServer server(io, std::move(replies.value()));
  const std::string bind = o.bind.empty() ? config.tracking.host : o.bind;
  const auto port = static_cast<std::uint16_t>(o.port >= 0 ? o.port : config.tracking.port);
  if (const auto failed = server.start(bind, port)) return die(*failed);
  std::printf("imc-tracksim: listening on %s:%u\n", bind.c_str(),
              static_cast<unsigned>(server.port()));
  std::fflush(stdout);
  spdlog::info("imc-tracksim: serving {} ({} replies, lockstep)", o.capture_path, count);
  auto shutdown = [&](const char* why) {
    spdlog::info("imc-tracksim: {}: {} requests, {} replies, {} bad, {} sessions ended", why,
                 server.stats().requests, server.stats().replies, server.stats().bad_requests,
                 server.stats().ended);
    server.close();
    io.stop();
  };
  run_until_stopped(io, o.exit_after_s, shutdown);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imc::protocol;
  using namespace imc::tracksim;
  CLI::App cli{
      "imc-tracksim: tracking server with scripted or recorded motion (ASCII protocol, DESIGN.md "
      "§6)"};
  Options o;
  imc::app::add_common_options(cli, o.common);
  cli.add_option("--port", o.port,
                 "TCP port to serve (0: a free port; default: [tracking] server in the config)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--bind", o.bind, "address to listen on (default: the host of [tracking] server)");
  auto* script_opt =
      cli.add_option("--script", o.script_path, "motion script (default: the bundled one)");
  cli.add_option("--recording", o.recording_path,
                 "recorded stream of '<t> <reply>' lines (the --dump format)")
      ->excludes(script_opt);
  auto* capture_opt = cli.add_option(
      "--capture", o.capture_path,
      "serve a capture's replies to an 'imc-master --lockstep' (imc-replay run --processes)");
  capture_opt->excludes(script_opt)->excludes("--recording");
  cli.add_option("--exit-after", o.exit_after_s,
                 "stop serving after this many seconds (0: run until a signal)")
      ->check(CLI::Range(0.0, 1e7));
  cli.add_flag("--dump", o.dump,
               "print the replies of each tick ('<t> <reply>') instead of serving");
  cli.add_option("--rate", o.rate_hz, "ticks per second for --dump (default: [tracking] rate_hz)")
      ->check(CLI::Range(0.001, 100000.0));
  auto* duration_opt =
      cli.add_option("--duration", o.duration_s,
                     "seconds to dump (default: the script's or recording's length)")
          ->check(CLI::Range(0.0, 1e6));
  auto* window_opt =
      cli.add_flag("--window", o.window,
                   "show the room and drive the glasses and joystick from the keyboard "
                   "(with --script/--recording: show that motion); docs/tracksim_script.md");
  window_opt->excludes("--dump")->excludes(duration_opt)->excludes(capture_opt);
  capture_opt->excludes("--dump");
  auto* record_opt = cli.add_option(
      "--record-script", o.record_script_path,
      "with --window: write the driven motion to this script file when the window closes");
  record_opt->needs(window_opt)->excludes(script_opt)->excludes("--recording");
  cli.add_option("--record-interval", o.record_interval_s,
                 "seconds between recorded waypoints (multiple of 0.01)")
      ->check(CLI::Range(0.01, 10.0))
      ->needs(record_opt);
  cli.add_option("--screenshot", o.screenshot_path,
                 "with --window: write the window as PNG when it closes (and on F12)")
      ->needs(window_opt);
  cli.add_option("--window-size", o.window_size, "with --window: WIDTHxHEIGHT (default 1280x600)")
      ->needs(window_opt);
  cli.add_flag("--from-first-request", o.from_first_request,
               "the motion starts at the first request (the master's first GET), not when the "
               "server starts listening")
      ->excludes(window_opt)
      ->excludes("--dump")
      ->excludes(capture_opt);
  cli::DtrackFlags dtrack;
  cli::add_dtrack_options(cli, dtrack);
  CLI11_PARSE(cli, argc, argv);
  if (!imc::app::init_logging(o.common)) return 2;
  const auto config = imc::app::load_config_or_report(o.common);
  if (!config) return 2;

  auto die = [](const std::string& why) {
    std::fprintf(stderr, "imc-tracksim: %s\n", why.c_str());
    return 2;
  };
#if IMC_WITH_RENDER
  int window_width = 0, window_height = 0;
#endif
  if (o.window) {
#if IMC_WITH_RENDER
    if (!parse_size(o.window_size, window_width, window_height))
      return die("--window-size: expected WIDTHxHEIGHT, each 64..8192, got '" + o.window_size +
                 "'");
    const double steps = o.record_interval_s * 100.0;
    if (std::fabs(steps - std::round(steps)) > 1e-6)
      return die("--record-interval: " + std::to_string(o.record_interval_s) +
                 " s is not a multiple of 0.01 s");
#else
    return die(
        "--window: this build has no render/ (configured with IMC_HEADLESS, or GL, GLFW, epoxy, "
        "OpenAL, "
        "imgui or stb were missing); the headless server still runs without --window");
#endif
  }

  if (!o.capture_path.empty()) return serve_capture(o, *config);

  // The motion source.
  SampleSource source;
  double length_s = 0.0;
  std::string error;
  const bool keyboard = o.window && o.script_path.empty() && o.recording_path.empty();
  if (keyboard) {
    // The window drives the motion itself.
  } else if (!o.recording_path.empty()) {
    const auto text = read_file(o.recording_path, error);
    if (!text) return die(error);
    auto rec = TrackingRecording::parse(*text, o.recording_path);
    if (!rec.ok()) return die(rec.error);
    length_s = rec.value->duration_s();
    source = [r = std::move(*rec.value)](double t) { return r.sample(t); };
  } else {
    std::string text = kDefaultScript;
    std::string name = "default.track";
    if (!o.script_path.empty()) {
      const auto file = read_file(o.script_path, error);
      if (!file) return die(error);
      text = *file;
      name = o.script_path;
    }
    auto script = TrackSimScript::parse(text, name);
    if (!script.ok()) return die(script.error);
    length_s = script.value->duration_s();
    source = [s = std::move(*script.value)](double t) { return s.sample(t); };
  }

  if (!dtrack.target.empty()) {
    return cli::run_dtrack(dtrack, *config, served_motion(std::move(source), length_s, false),
                           length_s, o.exit_after_s, o.rate_hz);
  }

  if (o.dump) {
    const double rate = o.rate_hz > 0.0 ? o.rate_hz : static_cast<double>(config->tracking_rate_hz);
    const double duration = o.duration_s >= 0.0 ? o.duration_s : length_s;
    const auto ticks = static_cast<std::uint64_t>(std::floor(duration * rate + 0.5));
    constexpr std::uint64_t kBatch = 1000;  // bounded memory for long dumps
    for (std::uint64_t first = 0; first < ticks; first += kBatch) {
      const std::string lines = dump_lines(source, rate, first, std::min(kBatch, ticks - first));
      std::fwrite(lines.data(), 1, lines.size(), stdout);
    }
    return std::fflush(stdout) == 0 ? 0 : 1;
  }

#if IMC_WITH_RENDER
  if (o.window) {
    gui::WindowRun run;
    run.bind = o.bind.empty() ? config->tracking.host : o.bind;
    run.port = static_cast<std::uint16_t>(o.port >= 0 ? o.port : config->tracking.port);
    run.width = window_width;
    run.height = window_height;
    run.exit_after_s = o.exit_after_s;
    run.record_script_path = o.record_script_path;
    run.record_interval_s = o.record_interval_s;
    run.screenshot_path = o.screenshot_path;
    if (!keyboard) {
      run.playback = source;
      run.playback_name = o.recording_path.empty()
                              ? (o.script_path.empty() ? "the default script" : o.script_path)
                              : o.recording_path;
    }
    return gui::run_window(run, *config);
  }
#endif

  boost::asio::io_context io;
  imc::protocol::net::SteadyClock clock;
  imc::protocol::net::TrackingServer server(
      io, clock, served_motion(std::move(source), length_s, o.from_first_request));
  const std::string bind = o.bind.empty() ? config->tracking.host : o.bind;
  const auto port = static_cast<std::uint16_t>(o.port >= 0 ? o.port : config->tracking.port);
  if (const auto started = server.start(bind, port); !started) {
    std::fprintf(stderr, "imc-tracksim: %s\n", started.error().message().c_str());
    return 1;
  }
  // The one line on stdout: scripts and tests read the port from it (useful with --port 0).
  std::printf("imc-tracksim: listening on %s:%u\n", bind.c_str(),
              static_cast<unsigned>(server.port()));
  std::fflush(stdout);
  spdlog::info("imc-tracksim: serving {} ({} s of motion)",
               o.recording_path.empty()
                   ? (o.script_path.empty() ? "the default script" : o.script_path)
                   : o.recording_path,
               length_s);

  auto shutdown = [&](const char* why) {
    spdlog::info("imc-tracksim: {}: {} requests, {} replies, {} skipped, {} bad", why,
                 server.stats().requests, server.stats().replies, server.stats().skipped,
                 server.stats().bad_requests);
    server.close();
    io.stop();
  };
  run_until_stopped(io, o.exit_after_s, shutdown);
  return 0;
}
