// imc-tracksim: a tracking server speaking the ASCII protocol (DESIGN.md §6) to any
// number of clients, playing a motion script (docs/tracksim_script.md; the bundled
// default when none is given) or a recorded stream. `--dump` prints the replies it
// would send at each tick instead of serving. `--window` (builds with render/) shows
// the room and drives the glasses and the joystick from the keyboard
// (tracksim/gui/window.h), recording the motion as a script on request.
// One io_context thread; SIGINT/SIGTERM and --exit-after end it cleanly (exit code 0).
#include <cstdio>
#include <string>
#include <string_view>

#include "app/program.h"
#include "record/file_io.h"
#include "tracksim/cli/dtrack_run.h"
#include "tracksim/motion.h"
#include "tracksim/net/serve.h"
#if IMC_WITH_RENDER
#include "tracksim/gui/window.h"
#endif

namespace {

// The bundled default script, compiled in (tracksim/scripts/default.track).
constexpr const char* kDefaultScript =
#include "default_track.inc"
    ;

constexpr std::uint64_t kMaxInputBytes = 64u << 20;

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

void add_flags(CLI::App& cli, Options& o) {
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
}

int fail(int code, const std::string& why) {
  std::fprintf(stderr, "imc-tracksim: %s\n", why.c_str());
  return code;
}

// The motion named by the flags: a recording, a script file or the bundled script.
imc::base::Result<imc::tracksim::Motion> load_motion(const Options& o) {
  using imc::tracksim::MotionKind;
  if (o.recording_path.empty() && o.script_path.empty())
    return imc::tracksim::parse_motion(MotionKind::script, kDefaultScript, "default.track");
  const bool recording = !o.recording_path.empty();
  const std::string& path = recording ? o.recording_path : o.script_path;
  auto bytes = imc::record::read_file(path, kMaxInputBytes);
  if (!bytes) return std::move(bytes).error();
  const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
  return imc::tracksim::parse_motion(recording ? MotionKind::recording : MotionKind::script, text,
                                     path);
}

std::string motion_name(const Options& o) {
  if (!o.recording_path.empty()) return o.recording_path;
  return o.script_path.empty() ? "the default script" : o.script_path;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imc;
  CLI::App cli{
      "imc-tracksim: tracking server with scripted or recorded motion (ASCII protocol, DESIGN.md "
      "§6)"};
  Options o;
  add_flags(cli, o);
  tracksim::cli::DtrackFlags dtrack;
  tracksim::cli::add_dtrack_options(cli, dtrack);
  CLI11_PARSE(cli, argc, argv);
  if (!app::init_logging(o.common)) return 2;
  const auto config = app::load_config_or_report(o.common);
  if (!config) return 2;

  tracksim::net::ServeOptions serve;
  serve.bind = o.bind.empty() ? config->tracking.host : o.bind;
  serve.port = static_cast<std::uint16_t>(o.port >= 0 ? o.port : config->tracking.port);
  serve.exit_after_s = o.exit_after_s;
  // The one line on stdout: scripts and tests read the port from it (useful with --port 0).
  serve.on_listening = [](const std::string& bind, std::uint16_t port) {
    std::printf("imc-tracksim: listening on %s:%u\n", bind.c_str(), static_cast<unsigned>(port));
    std::fflush(stdout);
  };
#if IMC_WITH_RENDER
  tracksim::gui::WindowRun run;
  if (o.window) {
    if (auto set = tracksim::gui::set_window_size(run, o.window_size); !set)
      return fail(2, set.error().message());
    if (auto set = tracksim::gui::set_record_interval(run, o.record_interval_s); !set)
      return fail(2, set.error().message());
  }
#else
  if (o.window) {
    return fail(2,
                "--window: this build has no render/ (configured with IMC_HEADLESS, or GL, GLFW, "
                "epoxy, OpenAL, imgui or stb were missing); the headless server still runs "
                "without --window");
  }
#endif
  if (!o.capture_path.empty()) {
    const auto served = tracksim::net::serve_capture(serve, o.capture_path);
    return served ? 0 : fail(2, served.error().message());
  }

  const bool keyboard = o.window && o.script_path.empty() && o.recording_path.empty();
  tracksim::Motion motion;  // the keyboard's: the window drives it itself
  if (!keyboard) {
    auto loaded = load_motion(o);
    if (!loaded) return fail(2, loaded.error().message());
    motion = std::move(loaded.value());
  }
  if (!dtrack.target.empty()) {
    auto options = tracksim::cli::dtrack_serve_options(dtrack, *config, o.rate_hz, o.exit_after_s);
    if (!options) return fail(2, options.error().message());
    options->on_sending = [](const std::string& host, std::uint16_t port) {
      std::printf("imc-tracksim: dtrack to %s:%u\n", host.c_str(), static_cast<unsigned>(port));
      std::fflush(stdout);
    };
    const auto sent = tracksim::net::serve_dtrack(options.value(), motion, motion_name(o));
    return sent ? 0 : fail(1, sent.error().message());
  }
  if (o.dump) {
    const double rate = o.rate_hz > 0.0 ? o.rate_hz : static_cast<double>(config->tracking_rate_hz);
    tracksim::dump_motion(
        motion.source, rate, o.duration_s >= 0.0 ? o.duration_s : motion.length_s,
        [](std::string_view lines) { std::fwrite(lines.data(), 1, lines.size(), stdout); });
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
#if IMC_WITH_RENDER
  if (o.window) {
    run.bind = serve.bind;
    run.port = serve.port;
    run.exit_after_s = o.exit_after_s;
    run.record_script_path = o.record_script_path;
    run.screenshot_path = o.screenshot_path;
    if (!keyboard) {
      run.playback = motion.source;
      run.playback_name = motion_name(o);
    }
    return tracksim::gui::run_window(run, *config);
  }
#endif
  const auto served =
      tracksim::net::serve_motion(serve, motion, motion_name(o), o.from_first_request);
  return served ? 0 : fail(1, served.error().message());
}
