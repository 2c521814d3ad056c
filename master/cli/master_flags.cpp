#include "master/cli/master_flags.h"

#include "master/net/mesh_library.h"

#include <sstream>

#include "imc/version.h"
#include "master/cli/dtrack_options.h"
#include "master/net/mesh_library.h"
#include "protocol/net/session_key.h"

namespace imc::master::cli {

namespace {

void add_session_flags(CLI::App& cli, MasterFlags& f) {
  cli.add_flag("--headless", f.headless, "run without a window or GUI");
  cli.add_option("--tracking", f.tracking,
                 "tracking server HOST:PORT (default: [tracking] server)");
  cli.add_option("--dtrack", f.dtrack,
                 "read ART DTrack datagrams on UDP [HOST:]PORT (HOST: a local address, or a "
                 "multicast group to join) instead of a tracking server (docs/dtrack.md)");
  cli.add_option("--listen", f.listen,
                 "where replicas connect, HOST:PORT; port 0 picks a free one (default: [network] "
                 "master_listen)");
  cli.add_option("--exit-after", f.live.exit_after_s,
                 "stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  cli.add_option(
      "--record", f.record_path,
      "write a capture of every tracking event and operator input (replay with imc-replay)");
  cli.add_option("--command-log", f.log_path, "write the command log (hash chain) of the session");
  cli.add_option("--publish", f.publish,
                 "append the session to NATS JetStream: nats://HOST:PORT[,...][/SESSION] "
                 "(default: [publish] nats; docs/nats.md)");
  cli.add_option("--session-dir", f.session_dir,
                 "the sessions root: each run writes a session folder there (default: [session] "
                 "dir, else $XDG_STATE_HOME/imc/sessions)");
  f.resume =
      cli.add_option("--resume", f.resume_dir,
                     "continue the session of folder DIR (no DIR: the newest under the sessions "
                     "root) from its keyframe and write-ahead log")
          ->expected(0, 1);
  cli.add_option("--mesh-dir", f.mesh_dir,
                 "the mesh library: the save tool writes there, the load slots offer its newest "
                 "five meshes (default: [session] mesh_dir, else $XDG_DATA_HOME/imc/meshes)");
  cli.add_option("--sync", f.sync,
                 "UDP sync buffer target HOST:PORT, repeatable (default: [network] sync_udp)");
  cli.add_flag("--no-sync", f.no_sync, "send no UDP sync buffer");
  cli.add_option("--key-file", f.key_file,
                 "the session key replicas must prove (default: [network] key_file; "
                 "docs/network_lab.md)");
  cli.add_option("--rate", f.rate_hz, "tracking requests per second (default: [tracking] rate_hz)")
      ->check(CLI::Range(1.0, 1000.0));
  cli.add_option("--replica-queue-limit", f.queue_limit,
                 "unsent bytes per replica before it is dropped (default: [network])")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 32));
  cli.add_option("--stall-timeout-ms", f.live.stall_timeout_ms,
                 "a replica with unsent bytes this long is dropped")
      ->check(CLI::Range(100, 600000));
  cli.add_option("--send-buffer", f.live.send_buffer_bytes,
                 "SO_SNDBUF per replica in bytes (0: the OS default)")
      ->check(CLI::Range(0, 1 << 26));
  cli.add_flag("--json", f.json, "print a JSON object with counters after the final line");
}

void add_window_flags(CLI::App& cli, MasterFlags& f) {
  cli.add_option("--window", f.window_size,
                 "the master window's size WIDTHxHEIGHT (not --headless)");
  cli.add_option("--screenshot", f.screenshot,
                 "at exit, write the window's last frame with the GUI (PNG)");
  cli.add_option("--scene-screenshot", f.scene_screenshot,
                 "at exit, write the last frame without the GUI (PNG)");
  cli.add_option("--screenshot-dir", f.screenshot_dir,
                 "where the screenshot key (P, F12) and menu write");
  cli.add_flag("--no-gui", f.no_gui, "the user's view without the ImGui overlay");
  cli.add_flag("--no-joystick-prompt", f.no_joystick_prompt,
               "adopt a joystick without the info screen's 'press a button' wait");
  auto* test = cli.add_option_group("test-only", "for the end-to-end tests");
  test->add_option("--test-sphere", f.test_sphere_faces,
                   "start the session with a blob sphere of about this many faces (the lab's "
                   "resync figures)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{2000000}));
  test->add_option("--test-joystick", f.test_joystick,
                   "joystick states per frame from FILE instead of GLFW's joysticks");
  test->add_option("--test-keys", f.test_keys,
                   "FRAME:KEY,... key presses injected into the window (c p m d t F10 Escape "
                   "ctrl+z ctrl+y)");
  test->add_option(
      "--test-gui", f.test_gui,
      "FRAME:ACTION,... GUI buttons pressed / chat sent at those frames (pipes landscape blob save "
      "reset undo redo debug objects select=ID chat=TEXT)");
  cli.add_flag("--full-layout", f.full_layout,
               "an undecorated window beside the floor's in the layout of scripts/launch full");
  cli.add_flag("--eight-views", f.eight_views, "with --full-layout: the layout of eight views");
  cli.add_option("--window-scale", f.window_scale,
                 "with --full-layout: the layout's scale (default: [render] window_scale)")
      ->check(CLI::Range(0.01, 1.0));
}

void add_replay_flags(CLI::App& cli, MasterFlags& f) {
  auto* replay =
      cli.add_option_group("replay", "for imc-replay run --processes (imc-tracksim --capture)");
  replay->add_flag("--lockstep", f.live.lockstep,
                   "tracking in lockstep, as fast as the tracking server answers; the "
                   "session ends with its input");
  replay
      ->add_option("--wait-replicas", f.live.wait_replicas,
                   "start the tracking once this many replicas joined")
      ->check(CLI::Range(0, 64));
  replay->add_option("--operator-events", f.operator_events,
                     "with --lockstep: apply the operator events (GUI tools and commands) and the "
                     "joystick prompt of this capture at their input frames");
  replay->add_option("--session-start", f.session_start,
                     "the session's start, YYYY-MM-DDTHH:MM:SSZ, that saved meshes are named from "
                     "(default: now, UTC)");
}

base::Error bad_flag(const char* flag, std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, flag, {}, std::move(why)};
}

base::Result<config::Endpoint> endpoint(const std::string& text, const config::Endpoint& fallback,
                                        const char* flag) {
  if (text.empty()) return fallback;
  const auto e = config::parse_endpoint(text);
  if (!e) return bad_flag(flag, "expected HOST:PORT, got '" + text + "'");
  return *e;
}

// --test-sphere: the session starts on a blob sphere of about `faces` faces (20 n^2, as
// bench/engine_fixtures.h sphere()), for the lab's resync figures (tests/lab/lab.sh).
void add_test_sphere(net::LiveMasterOptions& o, std::int64_t faces) {
  double n = 1;
  while (20.0 * n * n < static_cast<double>(faces)) n += 1;
  o.start_commands.emplace_back(
      protocol::SetQuality{.edge_length_m = static_cast<float>(0.3 * 1.2 / n)});
  protocol::Create c;
  c.kind = protocol::ModellerKind::blob;
  c.shape = protocol::BlobShape::sphere;
  c.centre = {0, 1.1f, -0.3f};
  c.size_m = 0.3f;
  o.start_commands.emplace_back(std::move(c));
}

}  // namespace

void add_master_flags(CLI::App& cli, MasterFlags& f) {
  app::add_common_options(cli, f.common);
  add_session_flags(cli, f);
  add_window_flags(cli, f);
  add_replay_flags(cli, f);
}

base::Result<net::LiveMasterOptions> live_options(const MasterFlags& f,
                                                  const config::Config& config,
                                                  const record::CivilTime& now) {
  net::LiveMasterOptions o = f.live;
  auto track = endpoint(f.tracking, config.tracking, "--tracking");
  if (!track) return std::move(track).error();
  auto listen = endpoint(f.listen, config.master_listen, "--listen");
  if (!listen) return std::move(listen).error();
  o.tracking_host = track->host;
  o.tracking_port = track->port;
  o.listen_host = listen->host;
  o.listen_port = listen->port;
  o.rate_hz = f.rate_hz > 0.0 ? f.rate_hz : static_cast<double>(config.tracking_rate_hz);
  o.sync_interval_ms = config.sync_interval_ms;
  o.eye_separation_m = config.eye_separation_m;
  o.replica_queue_limit_bytes =
      f.queue_limit > 0 ? f.queue_limit : config.replica_queue_limit_bytes;
  o.build_id = std::string("imc-") + IMC_VERSION_STRING + " " + __VERSION__;
  // The mesh library; a replay of a capture (--operator-events) writes only to --mesh-dir.
  o.mesh_dir = !f.mesh_dir.empty()                ? f.mesh_dir
               : !f.operator_events.empty()       ? std::string()
               : !config.session_mesh_dir.empty() ? config.session_mesh_dir
                                                  : net::default_mesh_dir();
  o.core.gallery_after_write = true;  // new sessions (recorded; --operator-events: the capture's)
  o.core.quality_edge_length_m = static_cast<float>(config.quality_edge_length_m);
  o.core.input_filter = {.enabled = config.input.filter,
                         .min_cutoff_hz = config.input.min_cutoff_hz,
                         .beta_s_per_m = config.input.beta_s_per_m,
                         .d_cutoff_hz = config.input.d_cutoff_hz,
                         .speed_floor_m_per_s = config.input.speed_floor_m_per_s};
  o.core.surface_cursor = config.input.surface_cursor;
  o.core.landscape_cover_min = true;  // new sessions (recorded in the capture)
  o.core.scene_mode = config.scene_mode;
  o.core.help_images = true;    // new sessions (recorded in the capture, version 6)
  o.core.load_as_saved = true;  // new sessions (recorded in the capture)
  o.core.pipe_edit = true;      // new sessions (recorded with the drawing radius, 2.5 cm)
  o.core.cursor_mode =
      config.joystick_cursor_rotation ? CursorMode::joystick_rotation : CursorMode::eye_line;
  o.core.tool_selection = config.tool_selection == config::ToolSelectionMode::point
                              ? ToolSelection::point
                              : ToolSelection::touch;
  // Config [undo]: every instance keeps the same history, so the bounds travel as a command.
  const replica::UndoLimits undo =
      replica::clamp_limits(config.undo_max_edits, std::uint64_t{config.undo_memory_mb} << 20);
  if (undo != replica::kDefaultUndoLimits) {
    o.start_commands.emplace_back(
        protocol::SetUndoLimits{.max_edits = undo.max_edits, .max_bytes = undo.max_bytes});
  }
  if (f.test_sphere_faces > 0) add_test_sphere(o, f.test_sphere_faces);
  if (const std::string& path = f.key_file.empty() ? config.key_file : f.key_file; !path.empty()) {
    auto key = protocol::net::load_session_key(path);
    if (!key) return std::move(key).error().within("--key-file");
    o.session_key = *key;
  }
  if (!f.no_sync) {
    if (f.sync.empty()) {
      o.sync_targets.push_back({config.sync_udp.host, config.sync_udp.port});
      for (const auto& e : config.sync_unicast) o.sync_targets.push_back({e.host, e.port});
    }
    for (const auto& s : f.sync) {
      auto e = endpoint(s, {}, "--sync");
      if (!e) return std::move(e).error();
      o.sync_targets.push_back({e->host, e->port});
    }
  }
  if (f.session_start.empty()) {
    o.session_start = now;
  } else {
    auto t = record::parse_utc(f.session_start);
    if (!t) return std::move(t).error().within("--session-start");
    o.session_start = *t;
  }
  if (!f.operator_events.empty() && !o.lockstep) {
    return base::Error{base::ErrorKind::invalid_argument,
                       "",
                       {},
                       "--operator-events needs --lockstep (they are placed by input frame)"};
  }
  if (auto input = choose_tracking_input(config, f.dtrack, !f.tracking.empty(), f.rate_hz, o);
      !input)
    return std::move(input).error();
  return o;
}

net::SessionOptions session_options(const MasterFlags& f, const config::Config& config) {
  net::SessionOptions s;
  s.root = !f.session_dir.empty() ? f.session_dir : config.session_dir;
  s.wal_sync = config.session_wal_flush == "tick";
  s.wal_sync_interval_ms = config.session_wal_sync_interval_ms;
  s.keyframe_interval_s = config.session_keyframe_interval_s;
  s.keyframe_commands = config.session_keyframe_commands;
  s.keep = config.session_keep;
  s.max_total_bytes = config.session_max_total_mb << 20;
  return s;
}

base::Result<std::pair<int, int>> parse_window_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || w < 64 || h < 64 || w > 8192 || h > 8192 ||
      in.peek() != EOF) {
    return bad_flag("--window", "expected WIDTHxHEIGHT (64..8192), got '" + text + "'");
  }
  return std::pair<int, int>{w, h};
}

}  // namespace imc::master::cli
