// imc-master's command line: every flag bound to plain values (MasterFlags) and turned
// into the options of the running master (master/net/live_master.h) and of its window
// (master/gui/master_window.h). Parsing only; what runs is library code. Errors are the
// lines the program prints ("imc-master: --listen: expected HOST:PORT, got 'x'").
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "app/program.h"
#include "base/error.h"
#include "config/config.h"
#include "master/net/durable_session.h"
#include "master/net/live_master.h"

namespace imc::master::cli {

struct MasterFlags {
  app::CommonOptions common;
  bool headless = false;
  bool json = false;
  bool no_sync = false;
  std::string tracking, listen, record_path, log_path, mesh_dir;
  std::string dtrack;  // --dtrack [HOST:]PORT (docs/dtrack.md)
  std::vector<std::string> sync;
  double rate_hz = 0.0;         // 0: [tracking] rate_hz
  std::size_t queue_limit = 0;  // 0: [network] replica_queue_limit_bytes
  // Bound straight into the master's options: exit_after_s, stall_timeout_ms,
  // send_buffer_bytes, lockstep, wait_replicas.
  net::LiveMasterOptions live;
  std::string operator_events;
  std::string publish;  // --publish nats://HOST:PORT[/SESSION] (docs/nats.md)
  // Durable sessions (master/net/durable_session.h): the sessions root (empty: [session]
  // dir, else the XDG state home), and --resume [DIR] (resume set, DIR empty: the newest).
  std::string session_dir, resume_dir;
  CLI::Option* resume = nullptr;  // given (count() > 0), with or without DIR
  std::string session_start;      // empty: now (UTC)
  // The window.
  std::string window_size = "1024x768";
  std::string screenshot, scene_screenshot, screenshot_dir = ".";
  bool no_gui = false, full_layout = false, eight_views = false, no_joystick_prompt = false;
  double window_scale = 0.0;  // 0: [render] window_scale
  // The end-to-end tests' input (master/gui/test_hooks.h).
  std::string test_joystick, test_keys, test_gui;
  std::int64_t test_sphere_faces = 0;
  std::string key_file;  // --key-file, else [network] key_file  // tests/lab resync: start with a
                         // sphere of ~N faces
};

void add_master_flags(CLI::App& cli, MasterFlags& f);

// The running master's options from the flags and the room configuration, except the
// operator events (read_operator_input) and the joystick prompt (the window decides).
// `now` is the session start when --session-start is not given.
[[nodiscard]] base::Result<net::LiveMasterOptions> live_options(const MasterFlags& f,
                                                                const config::Config& config,
                                                                const record::CivilTime& now);

// The session folder's options from the flags and [session].
[[nodiscard]] net::SessionOptions session_options(const MasterFlags& f,
                                                  const config::Config& config);

// "WIDTHxHEIGHT", each 64..8192.
[[nodiscard]] base::Result<std::pair<int, int>> parse_window_size(const std::string& text);

}  // namespace imc::master::cli
