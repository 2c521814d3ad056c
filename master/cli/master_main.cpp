// imc-master: the master program (DESIGN.md §8). Reads the tracking server, turns input
// into commands with MasterCore, serves the replicas, and on exit prints
// `final seq=<N> hash=<hex>` (the same line every replica prints), plus a JSON object
// with counters under --json. The window with the master GUI comes with master/gui
// (builds without GL run --headless). This file parses the flags (master_flags.h),
// builds the running master (master/net/live_master.h), its session files and its
// window, and runs them.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "master/cli/master_flags.h"
#include "master/cli/publish_session.h"
#include "master/master_replay.h"
#include "master/net/durable_session.h"
#include "master/net/live_master.h"
#include "protocol/bytes.h"
#include "record/civil_time.h"
#include "record/lockstep.h"
#include "record/session_files.h"
#include "replica/scene.h"
#if IMC_WITH_GL
#include <memory>

#include "master/gui/master_window.h"
#include "render/view_layout.h"
#endif

namespace {

using namespace imc;

int usage(const base::Error& e) {
  std::fprintf(stderr, "imc-master: %s\n", e.message().c_str());
  return 2;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

record::CivilTime utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  return record::CivilTime{tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                           tm.tm_hour,        tm.tm_min,     tm.tm_sec};
}

// --operator-events FILE: the capture's operator input, applied by input frame.
base::Status add_operator_events(const std::string& path, master::net::LiveMasterOptions& o) {
  if (path.empty()) return base::Ok{};
  auto input = record::read_operator_input(path);
  if (!input) return std::move(input).error().within("--operator-events");
  // As the replay: the events of the intact chunks.
  if (input->damage) spdlog::warn("imc-master: --operator-events: {}", input->damage->message());
  o.core.await_button = input->await_button;
  // The capture's input settings (filter, surface cursor, tool selection, cursor mode,
  // landscape minimum; none for captures older than version 4), as the replay uses them.
  const master::MasterOptions recorded = master::master_options_for(input->info);
  o.core.input_filter = recorded.input_filter;
  o.core.surface_cursor = recorded.surface_cursor;
  o.core.tool_selection = recorded.tool_selection;
  o.core.cursor_mode = recorded.cursor_mode;
  o.core.landscape_cover_min = recorded.landscape_cover_min;
  // A mesh-library capture (version 5): its events hold the saves' outcome and slots.
  o.core.gallery_after_write = recorded.gallery_after_write;
  o.core.scene_mode = recorded.scene_mode;
  o.core.help_images = recorded.help_images;  // version 6
  o.core.load_as_saved = recorded.load_as_saved;
  o.core.pipe_edit = recorded.pipe_edit;  // version 8
  o.core.pipe_radius_m = recorded.pipe_radius_m;
  o.operator_events = std::move(input->events);
  spdlog::info("imc-master: {} operator event(s){}", o.operator_events.size(),
               o.core.await_button ? ", the joystick prompt at start" : "");
  return base::Ok{};
}

// The session folder: a new one, or with --resume the folder resumed (its state goes
// into the master's options).
base::Result<std::unique_ptr<master::net::DurableSession>> open_session(
    const master::cli::MasterFlags& flags, const config::Config& config,
    const record::CaptureInfo& info, const replica::Scene& start,
    master::net::LiveMasterOptions& o) {
  const master::net::SessionOptions so = master::cli::session_options(flags, config);
  std::optional<master::net::ResumedSession> resumed;
  if (flags.resume && flags.resume->count() > 0) {
    std::string dir = flags.resume_dir;
    if (dir.empty()) {
      auto newest = master::net::newest_session(
          so.root.empty() ? master::net::default_session_root() : so.root);
      if (!newest) return std::move(newest).error().within("--resume");
      dir = newest.value();
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto r = master::net::resume_session(dir);
    if (!r) return std::move(r).error().within("--resume");
    resumed = std::move(r.value());
    if (resumed->cut) spdlog::warn("imc-master: resume: {}", *resumed->cut);
    spdlog::info(
        "imc-master: resume: {} rebuilt at seq {} from the keyframe at seq {} in {:.1f} ms", dir,
        resumed->point->log.last_seq(), resumed->keyframe_seq,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    o.resume = resumed->point;
  }
  auto s = master::net::DurableSession::open(so, info, start, resumed ? &*resumed : nullptr);
  if (!s) return std::move(s).error().within("session");
  spdlog::info("imc-master: session folder {}", s.value()->dir());
  return s;
}

#if IMC_WITH_GL
// The window's options from the flags (its size already parsed); the test-only input
// read and parsed.
base::Result<master::gui::MasterWindowOptions> window_options(const master::cli::MasterFlags& f,
                                                              const config::Config& config,
                                                              std::pair<int, int> size) {
  master::gui::MasterWindowOptions wo;
  wo.width = size.first;
  wo.height = size.second;
  if (f.full_layout) {
    // One cell of the joined image, right of the (last eye set's) floor window.
    const float scale =
        static_cast<float>(f.window_scale > 0.0 ? f.window_scale : config.window_scale);
    for (const auto& p : render::full_layout(config, scale, f.eight_views)) {
      if (p.screen != "floor") continue;
      wo.x = p.x + p.width;
      wo.y = p.y;
      wo.width = p.width;
      wo.height = p.height;
      wo.decorated = false;
    }
  }
  wo.gui = !f.no_gui;
  wo.audio = config.audio_enabled;
  wo.volume = static_cast<float>(config.audio_volume);
  wo.joystick_mapping.undo_button = config.joystick_undo_button;
  wo.joystick_mapping.redo_button = config.joystick_redo_button;
  wo.joystick_mapping.trigger_button = config.joystick_trigger_button;
  wo.joystick_mapping.trigger_axis = config.joystick_trigger_axis;
  wo.joystick_mapping.trigger_dead_zone = static_cast<float>(config.joystick_trigger_dead_zone);
  wo.joystick_mapping.pull_out_button = config.joystick_pull_out_button;
  wo.joystick_mapping.cursor_up_button = config.joystick_cursor_up_button;
  wo.joystick_mapping.push_in_button = config.joystick_push_in_button;
  wo.joystick_mapping.cursor_down_button = config.joystick_cursor_down_button;
  wo.joystick_mapping.cursor_axis = config.joystick_cursor_axis;
  wo.joystick_mapping.axis_threshold = static_cast<float>(config.joystick_axis_threshold);
  wo.screenshot_dir = f.screenshot_dir;
  wo.final_screenshot = f.screenshot;
  wo.final_scene_screenshot = f.scene_screenshot;
  if (!f.test_joystick.empty()) {
    auto script = master::gui::read_joystick_script(f.test_joystick);
    if (!script) return std::move(script).error().within("--test-joystick");
    wo.test.joystick = std::move(script.value());
  }
  if (!f.test_keys.empty()) {
    auto keys = master::gui::parse_test_keys(f.test_keys);
    if (!keys) return std::move(keys).error().within("--test-keys");
    wo.test.keys = std::move(keys.value());
  }
  if (!f.test_gui.empty()) {
    auto gui = master::gui::parse_test_gui(f.test_gui);
    if (!gui) return std::move(gui).error().within("--test-gui");
    wo.test.gui = std::move(gui.value());
  }
  return wo;
}

void flush_log(master::gui::MasterWindow& window) {
  for (const auto& l : window.take_log()) {
    if (l.warning)
      spdlog::warn("{}", l.text);
    else
      spdlog::info("{}", l.text);
  }
}

// One light per replica: grey before WELCOME, green online, red offline or diverged.
std::vector<render::ReplicaLight> replica_lights(const master::net::ClientTable& table,
                                                 std::size_t replicas) {
  using master::net::ClientState;
  std::vector<render::ReplicaLight> out;
  for (const ClientState s : table.replica_states(replicas)) {
    out.push_back(s == ClientState::online     ? render::ReplicaLight::online
                  : s == ClientState::inactive ? render::ReplicaLight::inactive
                                               : render::ReplicaLight::failed);
  }
  return out;
}

// The window's frame and save hooks; the final frame's screenshot status goes to
// `finished`.
void attach_window(master::gui::MasterWindow& window, std::size_t replicas,
                   master::net::LiveMasterHooks& hooks, base::Status& finished) {
  hooks.on_frame = [&window, &finished, replicas](const master::net::LiveFrame& f,
                                                  master::net::LiveRequests& req) {
    master::gui::MasterFrame in;
    in.core = &f.core;
    in.input = &f.input;
    in.tx_bytes = f.broadcast.tx_bytes;
    in.rx_bytes = f.broadcast.rx_bytes;
    in.calc_ms = f.calc_ms;
    in.replicas = replica_lights(f.clients, replicas);
    if (f.last) {
      finished = window.finish(in);
      flush_log(window);
      return false;
    }
    master::gui::MasterFrameResult out;
    window.frame(in, out);
    flush_log(window);
    req.tools = std::move(out.effects.tools);
    req.commands = std::move(out.effects.commands);
    req.save_reduced = out.effects.save_reduced;
    req.quit = out.effects.quit;
    req.joystick = out.joystick;
    return !out.closed;
  };
  hooks.on_saved = [&window](const std::string& path, const replica::Scene& scene) {
    window.saved(path, scene);
    flush_log(window);
  };
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"imc-master: tracking + joystick in, commands out to the replicas (DESIGN.md §3)"};
  master::cli::MasterFlags flags;
  master::cli::add_master_flags(cli, flags);
  CLI11_PARSE(cli, argc, argv);
  if (!app::init_logging(flags.common)) return 2;
  const auto config = app::load_config_or_report(flags.common);
  if (!config) return 2;
  const bool screenshots = !flags.screenshot.empty() || !flags.scene_screenshot.empty();
#if !IMC_WITH_GL
  if (!flags.headless)
    spdlog::info("imc-master: this build has no master GUI (built without GL); running headless");
  if (screenshots) {
    std::fprintf(stderr,
                 "imc-master: --screenshot: this build renders nothing (built without GL)\n");
    return 2;
  }
#else
  if (flags.headless && screenshots) {
    std::fprintf(stderr, "imc-master: --screenshot needs the window (drop --headless)\n");
    return 2;
  }
  const auto window_size = master::cli::parse_window_size(flags.window_size);
  if (!window_size) return usage(window_size.error());
#endif
  auto options = master::cli::live_options(flags, *config, utc_now());
  if (!options) return usage(options.error());
  master::net::LiveMasterOptions& o = options.value();
  if (auto added = add_operator_events(flags.operator_events, o); !added)
    return usage(added.error());

  record::SessionFiles files;
  master::net::LiveMasterHooks hooks;
  master::net::record_session(files, hooks);
  hooks.on_listening = [&o](std::uint16_t port) {
    // The first line on stdout: scripts and tests read the port from it (--listen HOST:0).
    std::printf("imc-master: listening on %s:%u\n", o.listen_host.c_str(),
                static_cast<unsigned>(port));
    std::fflush(stdout);
  };
  hooks.on_dtrack_listening = [&o](std::uint16_t port) {  // the second line with DTrack
    std::printf("imc-master: dtrack on %s:%u\n", o.dtrack->address.c_str(),
                static_cast<unsigned>(port));
    std::fflush(stdout);
  };
#if IMC_WITH_GL
  std::unique_ptr<master::gui::MasterWindow> window;
  base::Status screenshot_status = base::Ok{};
  if (!flags.headless) {
    auto wo = window_options(flags, *config, window_size.value());
    if (!wo) return usage(wo.error());
    auto created = master::gui::MasterWindow::create(*config, wo.value());
    if (!created) {
      std::fprintf(stderr, "imc-master: %s (use --headless to run without a window)\n",
                   created.error().message().c_str());
      return 2;
    }
    window = std::move(created.value());
    // A real joystick: the info screen asks for a button until one is adopted.
    if (window->joystick_present() && !flags.no_joystick_prompt) o.core.await_button = true;
    flush_log(*window);
    attach_window(*window, config->replicas.size(), hooks, screenshot_status);
  }
#endif
  // Opened once the window decided about the joystick prompt, which the capture records.
  const std::string& config_path =
      flags.common.config_path.empty() ? app::default_config_path() : flags.common.config_path;
  const replica::Scene start;
  const record::CaptureInfo info = master::net::session_capture_info(o, read_text(config_path));
  if (auto opened =
          files.open(flags.record_path, flags.log_path, info, start.hash(), start.to_bytes());
      !opened) {
    return usage(opened.error());
  }
  auto session = open_session(flags, *config, info, start, o);
  if (!session) {
    std::fprintf(stderr, "imc-master: %s\n", session.error().message().c_str());
    return 1;
  }
  session.value()->install(hooks);
  auto published = master::cli::attach_publish(flags.publish, *config, info, o, hooks);
  if (!published) return usage(published.error());
  master::net::LiveMasterResult result;
  const base::Status ran = master::net::run_live_master(o, hooks, result);
  if (published.value()) published.value()->finish();
  base::Status written = files.finish();
  if (auto finished = session.value()->finish(); !finished && written) written = finished;
  if (!ran) {
    std::fprintf(stderr, "imc-master: %s\n", ran.error().message().c_str());
    return 1;
  }
  for (const auto& line : result.clients) spdlog::info("imc-master: {}", line);
  std::printf("final seq=%llu hash=%s\n", static_cast<unsigned long long>(result.seq),
              protocol::hex64(result.hash).c_str());
  if (flags.json) std::fputs(master::net::result_json(result).c_str(), stdout);
  std::fflush(stdout);
#if IMC_WITH_GL
  if (window) spdlog::info("imc-master: {}", describe(window->stats(), window->audio_status()));
  if (!screenshot_status) {
    std::fprintf(stderr, "imc-master: --screenshot: %s\n",
                 screenshot_status.error().message().c_str());
    return 1;
  }
#endif
  if (!written) {
    std::fprintf(stderr, "imc-master: %s\n", written.error().message().c_str());
    return 1;
  }
  return 0;
}
