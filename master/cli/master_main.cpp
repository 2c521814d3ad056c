// imc-master: the master program (DESIGN.md §8). Reads the tracking server, turns input
// into commands with MasterCore, serves the replicas, and on exit prints
// `final seq=<N> hash=<hex>` (the same line every replica prints), plus a JSON object
// with counters under --json. The GUI comes with master/gui; this build runs --headless.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/program.h"
#include "imc/version.h"
#include "master/cli/dtrack_options.h"
#include "master/master_replay.h"
#include "master/net/live_master.h"
#include "protocol/bytes.h"
#include "record/capture.h"
#include "record/file_io.h"
#include "record/json.h"
#include "record/lockstep.h"
#include "record/session_files.h"
#include "replica/scene.h"
#if IMC_WITH_GL
#include <memory>

#include "master/gui/master_window.h"
#include "render/view_layout.h"
#endif

namespace {

using imc::record::json_string;

std::string build_id() {
  return std::string("imc-") + IMC_VERSION_STRING + " " + __VERSION__;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void print_json(const imc::master::net::LiveMasterResult& r, const std::string& more) {
  const auto& t = r.tracking;
  const auto& b = r.broadcast;
  std::string clients = "[";
  for (std::size_t i = 0; i < r.clients.size(); ++i)
    clients += (i ? "," : "") + json_string(r.clients[i]);
  clients += "]";
  std::printf(
      "{\"seq\":%llu,\"hash\":\"%s\",\"commands\":%llu,\"input_frames\":%llu,\"tracking_replies\":%"
      "llu,"
      "\"tracking_timeouts\":%llu,\"tracking_malformed\":%llu,\"tracking_connections\":%llu,"
      "\"commands_sent\":%llu,\"snapshots_sent\":%llu,\"divergence_reports\":%llu,\"rejected_"
      "handshakes\":%llu,"
      "\"protocol_violations\":%llu,\"dropped_stuck\":%llu,\"admitted\":%llu,\"sync_sent\":%llu,"
      "\"stop_reason\":%s,\"clients\":%s%s}\n",
      static_cast<unsigned long long>(r.seq), imc::protocol::hex64(r.hash).c_str(),
      static_cast<unsigned long long>(r.commands), static_cast<unsigned long long>(r.input_frames),
      static_cast<unsigned long long>(t.replies), static_cast<unsigned long long>(t.timeouts),
      static_cast<unsigned long long>(t.malformed), static_cast<unsigned long long>(t.connections),
      static_cast<unsigned long long>(b.commands_sent),
      static_cast<unsigned long long>(b.snapshots_sent),
      static_cast<unsigned long long>(b.divergence_reports),
      static_cast<unsigned long long>(b.rejected_handshakes),
      static_cast<unsigned long long>(b.protocol_violations),
      static_cast<unsigned long long>(b.dropped_stuck), static_cast<unsigned long long>(b.admitted),
      static_cast<unsigned long long>(r.sync_sent), json_string(r.stop_reason).c_str(),
      clients.c_str(), more.c_str());
}

#if IMC_WITH_GL
// One light per replica from the client table: grey before WELCOME, green online, red
// offline or diverged. Connections that ended and were replaced (a replica rejoining
// gets a new client id) are dropped first, so there are not more lights than replicas.
std::vector<imc::render::ReplicaLight> replica_lights(const imc::master::net::ClientTable& table,
                                                      std::size_t replicas) {
  using imc::master::net::ClientState;
  auto entries = table.entries();
  while (entries.size() > replicas) {
    auto off = std::find_if(entries.begin(), entries.end(),
                            [](const auto& e) { return e.state == ClientState::offline; });
    if (off == entries.end()) break;
    entries.erase(off);
  }
  std::vector<imc::render::ReplicaLight> out;
  for (const auto& e : entries) {
    out.push_back(e.state == ClientState::online     ? imc::render::ReplicaLight::online
                  : e.state == ClientState::inactive ? imc::render::ReplicaLight::inactive
                                                     : imc::render::ReplicaLight::failed);
  }
  return out;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  using namespace imc;
  CLI::App cli{"imc-master: tracking + joystick in, commands out to the replicas (DESIGN.md §3)"};
  app::CommonOptions common;
  bool headless = false;
  bool json = false;
  bool no_sync = false;
  std::string tracking, listen, record_path, log_path, save_dir;
  std::vector<std::string> sync;
  master::net::LiveMasterOptions o;
  double rate_hz = 0.0;
  std::size_t queue_limit = 0;
  app::add_common_options(cli, common);
  cli.add_flag("--headless", headless, "run without a window or GUI");
  cli.add_option("--tracking", tracking, "tracking server HOST:PORT (default: [tracking] server)");
  std::string dtrack;
  cli.add_option("--dtrack", dtrack,
                 "read ART DTrack datagrams on UDP [HOST:]PORT (HOST: a local address, or a "
                 "multicast group to join) instead of a tracking server (docs/dtrack.md)");
  cli.add_option("--listen", listen,
                 "where replicas connect, HOST:PORT; port 0 picks a free one (default: [network] "
                 "master_listen)");
  cli.add_option("--exit-after", o.exit_after_s,
                 "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  cli.add_option(
      "--record", record_path,
      "write a capture of every tracking event and operator input (replay with imc-replay)");
  cli.add_option("--command-log", log_path, "write the command log (hash chain) of the session");
  cli.add_option("--save-dir", save_dir,
                 "directory for meshes saved with the save tool (default: not written)");
  cli.add_option("--sync", sync,
                 "UDP sync buffer target HOST:PORT, repeatable (default: [network] sync_udp)");
  cli.add_flag("--no-sync", no_sync, "send no UDP sync buffer");
  cli.add_option("--rate", rate_hz, "tracking requests per second (default: [tracking] rate_hz)")
      ->check(CLI::Range(1.0, 1000.0));
  cli.add_option("--replica-queue-limit", queue_limit,
                 "unsent bytes per replica before it is dropped (default: [network])")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 32));
  cli.add_option("--stall-timeout-ms", o.stall_timeout_ms,
                 "a replica with unsent bytes this long is dropped")
      ->check(CLI::Range(100, 600000));
  cli.add_option("--send-buffer", o.send_buffer_bytes,
                 "SO_SNDBUF per replica in bytes (0: the OS default)")
      ->check(CLI::Range(0, 1 << 26));
  cli.add_flag("--json", json, "print a JSON object with counters after the final line");
  std::string window_size = "1024x768", screenshot, scene_screenshot, screenshot_dir = ".";
  bool no_gui = false, full_layout = false, eight_views = false, no_joystick_prompt = false;
  double window_scale = 0.0;
  cli.add_option("--window", window_size, "the master window's size WIDTHxHEIGHT (not --headless)");
  cli.add_option("--screenshot", screenshot,
                 "at exit, write the window's last frame with the GUI (PNG)");
  cli.add_option("--scene-screenshot", scene_screenshot,
                 "at exit, write the last frame without the GUI (PNG)");
  cli.add_option("--screenshot-dir", screenshot_dir,
                 "where the screenshot key (P, F12) and menu write");
  cli.add_flag("--no-gui", no_gui, "the user's view without the ImGui overlay");
  cli.add_flag("--no-joystick-prompt", no_joystick_prompt,
               "adopt a joystick without the info screen's 'press a button' wait");
  std::string test_joystick, test_keys, test_gui;
  auto* test_group = cli.add_option_group("test-only", "for the end-to-end tests");
  test_group->add_option("--test-joystick", test_joystick,
                         "joystick states per frame from FILE instead of GLFW's joysticks");
  test_group->add_option(
      "--test-keys", test_keys,
      "FRAME:KEY,... key presses injected into the window (c p m d t F10 Escape)");
  test_group->add_option(
      "--test-gui", test_gui,
      "FRAME:ACTION,... GUI buttons pressed / chat sent at those frames (pipes landscape blob save "
      "reset debug chat=TEXT)");
  cli.add_flag("--full-layout", full_layout,
               "an undecorated window beside the floor's in the layout of scripts/launch full");
  cli.add_flag("--eight-views", eight_views, "with --full-layout: the layout of eight views");
  cli.add_option("--window-scale", window_scale,
                 "with --full-layout: the layout's scale (default: [render] window_scale)")
      ->check(CLI::Range(0.01, 1.0));
  auto* replay_group =
      cli.add_option_group("replay", "for imc-replay run --processes (imc-tracksim --capture)");
  replay_group->add_flag("--lockstep", o.lockstep,
                         "tracking in lockstep, as fast as the tracking server answers; the "
                         "session ends with its input");
  replay_group
      ->add_option("--wait-replicas", o.wait_replicas,
                   "start the tracking once this many replicas joined")
      ->check(CLI::Range(0, 64));
  std::string operator_events;
  replay_group->add_option(
      "--operator-events", operator_events,
      "with --lockstep: apply the operator events (GUI tools and commands) and the "
      "joystick prompt of this capture at their input frames");
  std::string session_start;
  replay_group->add_option(
      "--session-start", session_start,
      "the session's start, YYYY-MM-DDTHH:MM:SSZ, that saved meshes are named from "
      "(default: now, UTC)");
  CLI11_PARSE(cli, argc, argv);
  if (!app::init_logging(common)) return 2;
  const auto config = app::load_config_or_report(common);
  if (!config) return 2;
#if !IMC_WITH_GL
  if (!headless)
    spdlog::info("imc-master: this build has no master GUI (built without GL); running headless");
  if (!screenshot.empty() || !scene_screenshot.empty()) {
    std::fprintf(stderr,
                 "imc-master: --screenshot: this build renders nothing (built without GL)\n");
    return 2;
  }
#else
  if (headless && (!screenshot.empty() || !scene_screenshot.empty())) {
    std::fprintf(stderr, "imc-master: --screenshot needs the window (drop --headless)\n");
    return 2;
  }
  int window_w = 0, window_h = 0;
  {
    char x = 0;
    std::istringstream in(window_size);
    if (!(in >> window_w >> x >> window_h) || x != 'x' || window_w < 64 || window_h < 64 ||
        window_w > 8192 || window_h > 8192 || in.peek() != EOF) {
      std::fprintf(stderr, "imc-master: --window: expected WIDTHxHEIGHT (64..8192), got '%s'\n",
                   window_size.c_str());
      return 2;
    }
  }
#endif

  auto endpoint = [](const std::string& text, const config::Endpoint& fallback, const char* what,
                     config::Endpoint& out) {
    if (text.empty()) {
      out = fallback;
      return true;
    }
    const auto e = config::parse_endpoint(text);
    if (!e) {
      std::fprintf(stderr, "imc-master: %s: expected HOST:PORT, got '%s'\n", what, text.c_str());
      return false;
    }
    out = *e;
    return true;
  };
  config::Endpoint track_ep, listen_ep;
  if (!endpoint(tracking, config->tracking, "--tracking", track_ep)) return 2;
  if (!endpoint(listen, config->master_listen, "--listen", listen_ep)) return 2;
  o.tracking_host = track_ep.host;
  o.tracking_port = track_ep.port;
  o.listen_host = listen_ep.host;
  o.listen_port = listen_ep.port;
  o.rate_hz = rate_hz > 0.0 ? rate_hz : static_cast<double>(config->tracking_rate_hz);
  if (auto bad =
          master::cli::choose_tracking_input(*config, dtrack, !tracking.empty(), rate_hz, o)) {
    std::fprintf(stderr, "imc-master: %s\n", bad->c_str());
    return 2;
  }
  o.sync_interval_ms = config->sync_interval_ms;
  o.eye_separation_m = config->eye_separation_m;
  o.replica_queue_limit_bytes = queue_limit > 0 ? queue_limit : config->replica_queue_limit_bytes;
  o.build_id = build_id();
  o.save_dir = save_dir;
  o.core.quality_edge_length_m = static_cast<float>(config->quality_edge_length_m);
  if (!no_sync) {
    if (sync.empty()) {
      o.sync_targets.push_back({config->sync_udp.host, config->sync_udp.port});
      for (const auto& e : config->sync_unicast) o.sync_targets.push_back({e.host, e.port});
    }
    for (const auto& s : sync) {
      config::Endpoint e;
      if (!endpoint(s, {}, "--sync", e)) return 2;
      o.sync_targets.push_back({e.host, e.port});
    }
  }

  if (session_start.empty()) {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    o.session_start = record::CivilTime{tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                                        tm.tm_hour,        tm.tm_min,     tm.tm_sec};
  } else if (auto t = record::parse_utc(session_start)) {
    o.session_start = *t;
  } else {
    std::fprintf(stderr, "imc-master: --session-start: expected YYYY-MM-DDTHH:MM:SSZ, got '%s'\n",
                 session_start.c_str());
    return 2;
  }

  if (!operator_events.empty()) {
    if (!o.lockstep) {
      std::fprintf(
          stderr,
          "imc-master: --operator-events needs --lockstep (they are placed by input frame)\n");
      return 2;
    }
    auto bytes = record::read_file(operator_events);
    if (!bytes) {
      std::fprintf(stderr, "imc-master: --operator-events: %s\n", bytes.error().message().c_str());
      return 2;
    }
    const record::CaptureRead r = record::read_capture(bytes.value());
    if (!r.has_header) {
      std::fprintf(stderr, "imc-master: --operator-events: %s\n",
                   r.error ? r.error->message().c_str() : "no capture header");
      return 2;
    }
    // As the replay: the events of the intact chunks.
    if (r.error) spdlog::warn("imc-master: --operator-events: {}", r.error->message());
    o.core.await_button = r.capture.info.await_button;
    o.operator_events = record::lockstep_operators(r.capture);
    spdlog::info("imc-master: {} operator event(s){}", o.operator_events.size(),
                 o.core.await_button ? ", the joystick prompt at start" : "");
  }

  record::SessionFiles files;
  record::CaptureInfo info;
  info.session_name = "imc-master " + master::cli::tracking_input_address(o);
  info.source = "imc-master " + master::cli::tracking_input_text(o);
  info.config_toml =
      read_text(common.config_path.empty() ? app::default_config_path() : common.config_path);
  info.quality_edge_length_m = o.core.quality_edge_length_m;
  info.tracking_rate_hz = static_cast<std::uint32_t>(o.rate_hz);
  info.start_utc = record::format_utc(o.session_start);

  master::net::LiveMasterHooks hooks;
  hooks.on_input = [&](std::uint64_t t, bool timeout, const std::string& line) {
    files.on_input(t, timeout, line);
  };
  hooks.on_operator = [&](const record::InputEvent& e) { files.on_operator(e); };
  hooks.on_command = [&](const protocol::Command& c, std::uint64_t post) {
    files.on_command(c, post);
  };
  hooks.on_listening = [&](std::uint16_t port) {
    // The first line on stdout: scripts and tests read the port from it (--listen HOST:0).
    std::printf("imc-master: listening on %s:%u\n", o.listen_host.c_str(),
                static_cast<unsigned>(port));
    std::fflush(stdout);
  };
  hooks.on_dtrack_listening = [&](std::uint16_t port) {  // the second line with DTrack
    std::printf("imc-master: dtrack on %s:%u\n", o.dtrack->address.c_str(),
                static_cast<unsigned>(port));
    std::fflush(stdout);
  };
#if IMC_WITH_GL
  std::unique_ptr<master::gui::MasterWindow> window;
  std::string screenshot_error;
  if (!headless) {
    master::gui::MasterWindowOptions wo;
    wo.width = window_w;
    wo.height = window_h;
    if (full_layout) {
      // One cell of the joined image, right of the (last eye set's) floor window.
      const float scale =
          static_cast<float>(window_scale > 0.0 ? window_scale : config->window_scale);
      for (const auto& p : render::full_layout(*config, scale, eight_views)) {
        if (p.screen != "floor") continue;
        wo.x = p.x + p.width;
        wo.y = p.y;
        wo.width = p.width;
        wo.height = p.height;
        wo.decorated = false;
      }
    }
    wo.gui = !no_gui;
    wo.audio = config->audio_enabled;
    wo.volume = static_cast<float>(config->audio_volume);
    wo.screenshot_dir = screenshot_dir;
    wo.final_screenshot = screenshot;
    wo.final_scene_screenshot = scene_screenshot;
    if (!test_joystick.empty()) {
      auto script = master::gui::read_joystick_script(test_joystick);
      if (!script.error.empty()) {
        std::fprintf(stderr, "imc-master: --test-joystick: %s\n", script.error.c_str());
        return 2;
      }
      wo.test_joystick = std::move(script.frames);
    }
    if (!test_keys.empty()) {
      std::string bad;
      auto keys = master::gui::parse_test_keys(test_keys, &bad);
      if (!keys) {
        std::fprintf(stderr, "imc-master: --test-keys: %s\n", bad.c_str());
        return 2;
      }
      wo.test_keys = std::move(*keys);
    }
    if (!test_gui.empty()) {
      std::string bad;
      auto gui = master::gui::parse_test_gui(test_gui, &bad);
      if (!gui) {
        std::fprintf(stderr, "imc-master: --test-gui: %s\n", bad.c_str());
        return 2;
      }
      wo.test_gui = std::move(*gui);
    }
    std::string why;
    window = master::gui::MasterWindow::create(*config, wo, &why);
    if (!window) {
      std::fprintf(stderr, "imc-master: %s (use --headless to run without a window)\n",
                   why.c_str());
      return 2;
    }
    if (window->joystick_present() && !no_joystick_prompt) {
      // A real joystick: the info screen asks for a button until one is adopted.
      o.core.await_button = true;
    }
    const std::size_t n_replicas = config->replicas.size();
    auto flush_log = [&] {
      for (const auto& l : window->take_log()) {
        if (l.warning)
          spdlog::warn("{}", l.text);
        else
          spdlog::info("{}", l.text);
      }
    };
    flush_log();
    hooks.on_frame = [&, n_replicas, flush_log](const master::net::LiveFrame& f,
                                                master::net::LiveRequests& req) {
      master::gui::MasterFrame in;
      in.core = &f.core;
      in.input = &f.input;
      in.tx_bytes = f.broadcast.tx_bytes;
      in.rx_bytes = f.broadcast.rx_bytes;
      in.calc_ms = f.calc_ms;
      in.replicas = replica_lights(f.clients, n_replicas);
      if (f.last) {
        screenshot_error = window->finish(in);
        flush_log();
        return false;
      }
      master::gui::MasterFrameResult out;
      window->frame(in, out);
      flush_log();
      req.tools = std::move(out.effects.tools);
      req.commands = std::move(out.effects.commands);
      req.quit = out.effects.quit;
      req.joystick = out.joystick;
      return !out.closed;
    };
    hooks.on_saved = [&, flush_log](const std::string& path, const replica::Scene& scene) {
      window->saved(path, scene);
      flush_log();
    };
  }
#endif
  // Opened once the window decided about the joystick prompt, which the capture records.
  info.await_button = o.core.await_button;
  const replica::Scene start;
  const auto start_bytes = start.to_bytes();
  if (auto failed = files.open(record_path, log_path, info, start.hash(), start_bytes)) {
    std::fprintf(stderr, "imc-master: %s\n", failed->c_str());
    return 2;
  }
  master::net::LiveMasterResult result;
  const std::string failed = master::net::run_live_master(o, hooks, result);
  const auto file_error = files.finish();
  if (!failed.empty()) {
    std::fprintf(stderr, "imc-master: %s\n", failed.c_str());
    return 1;
  }
  for (const auto& line : result.clients) spdlog::info("imc-master: {}", line);
  std::printf("final seq=%llu hash=%s\n", static_cast<unsigned long long>(result.seq),
              protocol::hex64(result.hash).c_str());
  if (json) print_json(result, master::cli::dtrack_json_members(o, result));
  std::fflush(stdout);
#if IMC_WITH_GL
  if (window) {
    const auto& ws = window->stats();
    spdlog::info(
        "imc-master: window: {} frames, mean {:.2f} ms; {} clicks, {} chimes ({}); {} screenshots, "
        "{} thumbnails",
        ws.frames, ws.frames ? ws.total_frame_ms / double(ws.frames) : 0.0, ws.clicks, ws.chimes,
        window->audio_status(), ws.screenshots, ws.thumbnails);
  }
  if (!screenshot_error.empty()) {
    std::fprintf(stderr, "imc-master: --screenshot: %s\n", screenshot_error.c_str());
    return 1;
  }
#endif
  if (file_error) {
    std::fprintf(stderr, "imc-master: %s\n", file_error->c_str());
    return 1;
  }
  return 0;
}
