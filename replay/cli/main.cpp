// imc-replay: captures and command logs — record a capture from a tracksim script,
// describe a file, print its hash chain, verify a capture against its expected hashes,
// run the nine-instance proof and fuzz it (replay/file_commands.h,
// replay/proof_commands.h), run it through the real programs (replay/processes) and
// render its scene (replay/render). This file only parses the flags and calls them.
// CLI11 directly (no imc_app) so the core-only and mingw-w64 builds have it too.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>

#if defined(_WIN32)
#include <io.h>
#define IMC_ISATTY(fd) _isatty(fd)
#else
#include <unistd.h>
#define IMC_ISATTY(fd) isatty(fd)
#endif

#include "config/config.h"
#include "imc/version.h"
#include "record/file_io.h"
#include "replay/cli/nats_source.h"
#include "replay/file_commands.h"
#include "replay/log.h"
#include "replay/proof_commands.h"
#include "replay/session_command.h"
#if IMC_REPLAY_HAS_PROCESSES
#include "replay/processes/process_run.h"
#endif
#if defined(IMC_REPLAY_HAS_RENDER)
#include "replay/render/render_command.h"
#endif

using namespace imc::replay;

namespace {

struct RecordFlags {
  RecordOptions options;
  std::string name;  // empty: the script's file name
  bool dtrack = false;
  imc::tracksim::DtrackFaults faults;
};

// run --processes: through the real programs (replay/processes/process_run.h).
struct ProcessFlags {
  bool processes = false;
  double timeout_s = 600.0;
  std::string bin_dir;
  bool keep_logs = false;
  std::vector<std::string> replica_args;  // test-only
  std::string expect_hash;                // test-only
};

CLI::App* add_record(CLI::App& app, RecordFlags& f) {
  auto* cmd = app.add_subcommand("record-script",
                                 "record a capture from an imc-tracksim script (no sockets)");
  cmd->add_option("script", f.options.script_path, "the motion script")->required();
  cmd->add_option("--out", f.options.out_path, "capture file to write")->required();
  cmd->add_option("--seconds", f.options.seconds, "session length")->capture_default_str();
  cmd->add_option("--name", f.name, "session name (default: the script's file name)");
  auto* dtrack = cmd->add_flag(
      "--dtrack", f.dtrack,
      "through the DTrack path: the script as imc-tracksim --dtrack's datagrams into the "
      "master's DTrack input ([tracking.dtrack] of --config)");
  cmd->add_option("--dtrack-duplicate", f.faults.duplicate_ppm,
                  "with --dtrack: datagrams per million sent twice")
      ->check(CLI::Range(0, 1000000))
      ->needs(dtrack);
  cmd->add_option("--dtrack-reorder", f.faults.reorder_ppm,
                  "with --dtrack: datagrams per million held back behind the next")
      ->check(CLI::Range(0, 1000000))
      ->needs(dtrack);
  cmd->add_option("--dtrack-seed", f.faults.seed, "with --dtrack: the seed of those faults")
      ->needs(dtrack);
  return cmd;
}

// record-script --dtrack: the datagrams imc-tracksim --dtrack would send in this room.
imc::tracksim::DtrackStreamOptions dtrack_stream(const imc::config::DtrackConfig& d,
                                                 const imc::tracksim::DtrackFaults& faults) {
  imc::tracksim::DtrackStreamOptions s;
  s.frame_rate_hz = static_cast<std::uint32_t>(d.frame_rate_hz);
  s.faults = faults;
  s.mapping.rotation = d.rotation;
  s.mapping.translation_m = d.translation_m;
  s.mapping.head_body = d.head_body;
  s.mapping.wand_flystick = d.wand_flystick;
  s.mapping.buttons = {d.buttons.trigger, d.buttons.pull_out, d.buttons.cursor_up,
                       d.buttons.push_in, d.buttons.cursor_down};
  s.mapping.cursor_axis = d.cursor_axis;
  return s;
}

CLI::App* add_verify(CLI::App& app, VerifyOptions& o) {
  auto* cmd = app.add_subcommand("verify", "replay a capture and compare with its expected hashes");
  cmd->add_option("capture", o.capture_path, "capture file")->required();
  cmd->add_option("--hash", o.hash_path,
                  "expected hashes (default: NAME.hash beside NAME.capture)");
  cmd->add_flag("--write", o.write, "write the hash file from this replay instead");
  cmd->add_flag("--input-only", o.input_only,
                "with --write: only the input chain, not the master's");
  return cmd;
}

CLI::App* add_run(CLI::App& app, RunOptions& o, ProcessFlags& p) {
  auto* cmd = app.add_subcommand(
      "run", "master logic + N replicas in one process, with seeded jitter: the proof");
  cmd->add_option("capture", o.capture_path, "capture file")->required();
  cmd->add_option("--replicas", o.replicas, "number of replicas")->capture_default_str();
  cmd->add_option("--jitter-seed", o.jitter_seed, "seed of the replicas' frame and stream jitter")
      ->capture_default_str();
  cmd->add_flag("--json", o.json, "one JSON object");
  cmd->add_option("--seconds", o.seconds, "only the capture's first SECONDS (a leading slice)")
      ->check(CLI::Range(0.0, 1e7));
  auto* processes = cmd->add_flag(
      "--processes", p.processes,
      "through real imc-tracksim, imc-master and imc-replica processes over loopback");
  cmd->add_option("--timeout", p.timeout_s, "with --processes: seconds for the whole run")
      ->check(CLI::Range(1.0, 86400.0))
      ->needs(processes);
  cmd->add_option("--bin-dir", p.bin_dir,
                  "with --processes: where the programs are (default: beside imc-replay)")
      ->needs(processes);
  cmd->add_flag("--keep-logs", p.keep_logs, "with --processes: keep the programs' logs")
      ->needs(processes);
  auto* test =
      cmd->add_option_group("test-only", "deliberate failures, for the tests of --processes");
  test->add_option("--replica-arg", p.replica_args, "I:ARG - add ARG to replica I's command line")
      ->needs(processes);
  test->add_option("--expect-hash", p.expect_hash,
                   "compare with this final hash, not the in-process one")
      ->needs(processes);
  return cmd;
}

CLI::App* add_fuzz(CLI::App& app, FuzzOptions& o) {
  auto* cmd = app.add_subcommand("fuzz", "many jitter seeds, optionally with injected divergences");
  cmd->add_option("--capture", o.capture_path, "capture file")->required();
  cmd->add_option("--seeds", o.seeds, "jitter seeds to run (env IMC_FUZZ_SEEDS overrides)")
      ->capture_default_str();
  cmd->add_option("--first-seed", o.first_seed, "first jitter seed")->capture_default_str();
  cmd->add_option("--inject", o.inject_rate, "probability per replica frame of an injected fault")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--replicas", o.replicas, "number of replicas")->capture_default_str();
  cmd->add_option("--min-injections", o.min_injections,
                  "fail unless at least this many faults were injected");
  cmd->add_flag("--json", o.json, "one JSON object");
  return cmd;
}

#if defined(IMC_REPLAY_HAS_RENDER)
CLI::App* add_render(CLI::App& app, imc::replay::render::RenderCommandOptions& o) {
  auto* cmd = app.add_subcommand(
      "render", "headless screenshots of a capture's final scene (offscreen OpenGL)");
  cmd->add_option("capture", o.capture_path, "capture file")->required();
  cmd->add_option("--view", o.views, "SCREEN:EYE, e.g. front:left (repeatable)");
  cmd->add_flag("--all", o.all, "every configured view (front_left.png ...)");
  cmd->add_option("--out", o.out_path, "PNG file (one --view)");
  cmd->add_option("--out-dir", o.out_dir, "folder for the PNGs (--all, several --view)");
  cmd->add_option("--width", o.width, "pixels (default: the screen's, times --scale)");
  cmd->add_option("--height", o.height, "pixels (default: the screen's, times --scale)");
  cmd->add_option("--scale", o.scale, "fraction (0, 1] of the screen's pixels")
      ->capture_default_str();
  cmd->add_option("--at", o.at_seq,
                  "the scene as of this command sequence number (default: the end)");
  cmd->add_option("--config", o.config_path,
                  "room configuration (default: the one stored in the capture)");
  return cmd;
}
#endif

// record-script: the capture's header from the room configuration (the bundled one
// unless --config names another).
int record_script_with_config(RecordFlags f, const std::string& config_path) {
  const std::string path = config_path.empty() ? IMC_DEFAULT_CONFIG : config_path;
  auto bytes = imc::record::read_file(path);
  if (!bytes) {
    log(Level::error, bytes.error().message());
    return kExitUsage;
  }
  imc::record::CaptureInfo& info = f.options.info;
  info.config_toml.assign(bytes.value().begin(), bytes.value().end());
  const auto config = imc::config::load_string(info.config_toml, path);
  if (!config.ok()) {
    log(Level::error, config.error().message());
    return kExitUsage;
  }
  info.quality_edge_length_m = static_cast<float>(config->quality_edge_length_m);
  info.tracking_rate_hz = static_cast<std::uint32_t>(config->tracking_rate_hz);
  info.input_filter = config->input.filter;  // [input]: as imc-master records it
  info.filter_min_cutoff_hz = config->input.min_cutoff_hz;
  info.filter_beta_s_per_m = config->input.beta_s_per_m;
  info.filter_d_cutoff_hz = config->input.d_cutoff_hz;
  info.filter_speed_floor_m_per_s = config->input.speed_floor_m_per_s;
  info.surface_cursor = config->input.surface_cursor;
  info.cursor_mode = config->joystick_cursor_rotation ? 1 : 0;
  info.landscape_cover_min = true;  // as imc-master records new sessions
  info.scene_mode = config->scene_mode;
  info.help_images = true;    // as imc-master records new sessions
  info.load_as_saved = true;  // as imc-master records new sessions
  info.pipe_edit = true;      // as imc-master records new sessions (drawing radius 2.5 cm)
  info.tool_selection = config->tool_selection == imc::config::ToolSelectionMode::point ? 1 : 0;
  info.session_name = f.name;
  if (f.dtrack) f.options.dtrack = dtrack_stream(config->dtrack, f.faults);
  return record_script(f.options, stdout);
}

int run_command(RunOptions o, const ProcessFlags& p) {
  if (!p.processes) {
    o.progress_bar = !o.json && IMC_ISATTY(1);
    return run(o, stdout);
  }
#if !IMC_REPLAY_HAS_PROCESSES
  log(Level::error, "--processes: not available in this build (POSIX processes)");
  return kExitUsage;
#else
  processes::ProcessRunOptions r;
  r.capture_path = o.capture_path;
  r.replicas = o.replicas;
  r.seconds = o.seconds;
  r.timeout_s = p.timeout_s;
  r.json = o.json;
  r.bin_dir = p.bin_dir;
  r.keep_logs = p.keep_logs;
  r.replica_args = p.replica_args;
  r.expect_hash = p.expect_hash;
  return processes::run_processes(r);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"imc-replay: captures and command logs: record, info, hash chains, verify"};
  app.set_version_flag("--version", std::string("imc-replay ") + IMC_VERSION_STRING);
  std::string level = "info";
  std::string config_path;
  app.add_option("--log-level", level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  app.add_option("--config", config_path, "room configuration (TOML); default: the bundled one");
  app.require_subcommand(1);

  RecordFlags rec;
  auto* record_cmd = add_record(app, rec);
  std::string info_path;
  bool info_json = false;
  auto* info_cmd = app.add_subcommand("info", "describe a capture or command log");
  info_cmd->add_option("file", info_path, "capture or command log")->required();
  info_cmd->add_flag("--json", info_json, "one JSON object");
  std::string scene_path;
  bool scene_json = false;
  auto* scene_cmd = app.add_subcommand(
      "scene", "the master's final Scene after a capture: its objects (kind, faces, transform)");
  scene_cmd->add_option("capture", scene_path, "capture")->required();
  scene_cmd->add_flag("--json", scene_json, "one JSON object");
  ChainOptions ch;
  auto* chain_cmd = app.add_subcommand("chain", "print the per-event / per-command hash chain");
  chain_cmd->add_option("file", ch.path, "capture or command log")->required();
  chain_cmd->add_flag("--input", ch.input,
                      "the input chain of a capture (parsed tracking replies)");
  chain_cmd->add_flag("--json", ch.json,
                      "one JSON object per command: seq, command, post_hash, content_hash, "
                      "document_hash, undo/redo depth, the edit an UNDO or REDO moved");
  std::string session_dir;
  auto* session_cmd = app.add_subcommand(
      "session", "check an imc-master session folder: its log's chain, its capture's replay");
  session_cmd->add_option("dir", session_dir, "session folder (holding master.clog)")->required();
  VerifyOptions ver;
  auto* verify_cmd = add_verify(app, ver);
  RunOptions run_o;
  ProcessFlags proc;
  auto* run_cmd = add_run(app, run_o, proc);
  FuzzOptions fz;
  auto* fuzz_cmd = add_fuzz(app, fz);
#if defined(IMC_REPLAY_HAS_RENDER)
  imc::replay::render::RenderCommandOptions ren;
  auto* render_cmd = add_render(app, ren);
#endif

  CLI11_PARSE(app, argc, argv);
  if (!set_log_level(level)) {
    log(Level::error, "unknown --log-level '" + level + "'");
    return kExitUsage;
  }
  // A capture from the session log on NATS JetStream (nats://HOST:PORT/SESSION).
  for (std::string* path : {&info_path, &scene_path, &ch.path, &ver.capture_path,
                            &run_o.capture_path, &fz.capture_path}) {
    if (auto resolved = imc::replay::cli::resolve_nats_path(*path); !resolved) {
      log(Level::error, resolved.error().message());
      return kExitUsage;
    }
  }
#if defined(IMC_REPLAY_HAS_RENDER)
  if (auto resolved = imc::replay::cli::resolve_nats_path(ren.capture_path); !resolved) {
    log(Level::error, resolved.error().message());
    return kExitUsage;
  }
#endif
  if (record_cmd->parsed()) return record_script_with_config(rec, config_path);
  if (info_cmd->parsed()) return info(info_path, info_json, stdout);
  if (chain_cmd->parsed()) return chain(ch, stdout);
  if (scene_cmd->parsed()) return scene(scene_path, scene_json, stdout);
  if (session_cmd->parsed()) return session(session_dir, stdout);
  if (verify_cmd->parsed()) return verify(ver, stdout);
  if (run_cmd->parsed()) return run_command(run_o, proc);
  if (fuzz_cmd->parsed()) {
    if (const char* env = std::getenv("IMC_FUZZ_SEEDS"); env && *env)
      fz.seeds = std::strtoull(env, nullptr, 10);
    return fuzz(fz, stdout);
  }
#if defined(IMC_REPLAY_HAS_RENDER)
  if (render_cmd->parsed()) {
    if (ren.config_path.empty()) ren.config_path = config_path;  // imc-replay --config X render ...
    return imc::replay::render::render(ren);
  }
#endif
  return kExitUsage;
}
