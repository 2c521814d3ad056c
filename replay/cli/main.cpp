// imc-replay: captures and command logs — record a capture from a tracksim script,
// describe a file, print its hash chain, verify a capture against its expected hashes,
// and (with the engine) run the nine-instance proof and fuzz it (engine_commands.h).
// CLI11 directly (no imc_app) so the core-only and mingw-w64 builds have it too.
#include <CLI/CLI.hpp>

#include "imc/version.h"
#include "replay/cli/commands.h"
#include "replay/cli/engine_commands.h"
#include "replay/log.h"
#if defined(IMC_REPLAY_HAS_RENDER)
#include "replay/render/render_command.h"
#endif

using namespace imc::replay;
using namespace imc::replay::cli;

int main(int argc, char** argv) {
  CLI::App app{"imc-replay: captures and command logs: record, info, hash chains, verify"};
  app.set_version_flag("--version", std::string("imc-replay ") + IMC_VERSION_STRING);
  std::string level = "info";
  std::string config_path;
  app.add_option("--log-level", level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  app.add_option("--config", config_path, "room configuration (TOML); default: the bundled one");
  app.require_subcommand(1);

  RecordOptions rec;
  auto* record = app.add_subcommand("record-script",
                                    "record a capture from an imc-tracksim script (no sockets)");
  record->add_option("script", rec.script_path, "the motion script")->required();
  record->add_option("--out", rec.out_path, "capture file to write")->required();
  record->add_option("--seconds", rec.seconds, "session length")->capture_default_str();
  record->add_option("--name", rec.name, "session name (default: the script's file name)");
  auto* rec_dtrack = record->add_flag(
      "--dtrack", rec.dtrack,
      "through the DTrack path: the script as imc-tracksim --dtrack's datagrams into the "
      "master's DTrack input ([tracking.dtrack] of --config)");
  record
      ->add_option("--dtrack-duplicate", rec.dtrack_duplicate_ppm,
                   "with --dtrack: datagrams per million sent twice")
      ->check(CLI::Range(0, 1000000))
      ->needs(rec_dtrack);
  record
      ->add_option("--dtrack-reorder", rec.dtrack_reorder_ppm,
                   "with --dtrack: datagrams per million held back behind the next")
      ->check(CLI::Range(0, 1000000))
      ->needs(rec_dtrack);
  record->add_option("--dtrack-seed", rec.dtrack_seed, "with --dtrack: the seed of those faults")
      ->needs(rec_dtrack);

  std::string info_path;
  bool info_json = false;
  auto* info_cmd = app.add_subcommand("info", "describe a capture or command log");
  info_cmd->add_option("file", info_path, "capture or command log")->required();
  info_cmd->add_flag("--json", info_json, "one JSON object");

  ChainOptions ch;
  auto* chain_cmd = app.add_subcommand("chain", "print the per-event / per-command hash chain");
  chain_cmd->add_option("file", ch.path, "capture or command log")->required();
  chain_cmd->add_flag("--input", ch.input,
                      "the input chain of a capture (parsed tracking replies)");

  VerifyOptions ver;
  auto* verify_cmd =
      app.add_subcommand("verify", "replay a capture and compare with its expected hashes");
  verify_cmd->add_option("capture", ver.capture_path, "capture file")->required();
  verify_cmd->add_option("--hash", ver.hash_path,
                         "expected hashes (default: NAME.hash beside NAME.capture)");
  verify_cmd->add_flag("--write", ver.write, "write the hash file from this replay instead");
  verify_cmd->add_flag("--input-only", ver.input_only,
                       "with --write: only the input chain, not the master's");

  RunOptions run_o;
  auto* run_cmd = app.add_subcommand(
      "run", "master logic + N replicas in one process, with seeded jitter: the proof");
  run_cmd->add_option("capture", run_o.capture_path, "capture file")->required();
  run_cmd->add_option("--replicas", run_o.replicas, "number of replicas")->capture_default_str();
  run_cmd
      ->add_option("--jitter-seed", run_o.jitter_seed,
                   "seed of the replicas' frame and stream jitter")
      ->capture_default_str();
  run_cmd->add_flag("--json", run_o.json, "one JSON object");
  run_cmd
      ->add_option("--seconds", run_o.seconds, "only the capture's first SECONDS (a leading slice)")
      ->check(CLI::Range(0.0, 1e7));
  auto* processes = run_cmd->add_flag(
      "--processes", run_o.processes,
      "through real imc-tracksim, imc-master and imc-replica processes over loopback");
  run_cmd->add_option("--timeout", run_o.timeout_s, "with --processes: seconds for the whole run")
      ->check(CLI::Range(1.0, 86400.0))
      ->needs(processes);
  run_cmd
      ->add_option("--bin-dir", run_o.bin_dir,
                   "with --processes: where the programs are (default: beside imc-replay)")
      ->needs(processes);
  run_cmd->add_flag("--keep-logs", run_o.keep_logs, "with --processes: keep the programs' logs")
      ->needs(processes);
  auto* run_test =
      run_cmd->add_option_group("test-only", "deliberate failures, for the tests of --processes");
  run_test
      ->add_option("--replica-arg", run_o.replica_args,
                   "I:ARG - add ARG to replica I's command line")
      ->needs(processes);
  run_test
      ->add_option("--expect-hash", run_o.expect_hash,
                   "compare with this final hash, not the in-process one")
      ->needs(processes);

  FuzzOptions fz;
  auto* fuzz_cmd =
      app.add_subcommand("fuzz", "many jitter seeds, optionally with injected divergences");
  fuzz_cmd->add_option("--capture", fz.capture_path, "capture file")->required();
  fuzz_cmd->add_option("--seeds", fz.seeds, "jitter seeds to run (env IMC_FUZZ_SEEDS overrides)")
      ->capture_default_str();
  fuzz_cmd->add_option("--first-seed", fz.first_seed, "first jitter seed")->capture_default_str();
  fuzz_cmd
      ->add_option("--inject", fz.inject_rate, "probability per replica frame of an injected fault")
      ->check(CLI::Range(0.0, 1.0));
  fuzz_cmd->add_option("--replicas", fz.replicas, "number of replicas")->capture_default_str();
  fuzz_cmd->add_option("--min-injections", fz.min_injections,
                       "fail unless at least this many faults were injected");
  fuzz_cmd->add_flag("--json", fz.json, "one JSON object");

#if defined(IMC_REPLAY_HAS_RENDER)
  imc::replay::render::RenderCommandOptions ren;
  auto* render_cmd = app.add_subcommand(
      "render", "headless screenshots of a capture's final scene (offscreen OpenGL)");
  render_cmd->add_option("capture", ren.capture_path, "capture file")->required();
  render_cmd->add_option("--view", ren.views, "SCREEN:EYE, e.g. front:left (repeatable)");
  render_cmd->add_flag("--all", ren.all, "every configured view (front_left.png ...)");
  render_cmd->add_option("--out", ren.out_path, "PNG file (one --view)");
  render_cmd->add_option("--out-dir", ren.out_dir, "folder for the PNGs (--all, several --view)");
  render_cmd->add_option("--width", ren.width, "pixels (default: the screen's, times --scale)");
  render_cmd->add_option("--height", ren.height, "pixels (default: the screen's, times --scale)");
  render_cmd->add_option("--scale", ren.scale, "fraction (0, 1] of the screen's pixels")
      ->capture_default_str();
  render_cmd->add_option("--at", ren.at_seq,
                         "the scene as of this command sequence number (default: the end)");
  render_cmd->add_option("--config", ren.config_path,
                         "room configuration (default: the one stored in the capture)");
#endif

  CLI11_PARSE(app, argc, argv);
  if (!set_log_level(level)) {
    log(Level::error, "unknown --log-level '" + level + "'");
    return kExitUsage;
  }
  rec.config_path = config_path;
  if (record->parsed()) return record_script(rec);
  if (info_cmd->parsed()) return info(info_path, info_json);
  if (chain_cmd->parsed()) return chain(ch);
  if (verify_cmd->parsed()) return verify(ver);
  if (run_cmd->parsed()) return run(run_o);
  if (fuzz_cmd->parsed()) return fuzz(fz);
#if defined(IMC_REPLAY_HAS_RENDER)
  if (render_cmd->parsed()) {
    if (ren.config_path.empty()) ren.config_path = config_path;  // imc-replay --config X render ...
    return imc::replay::render::render(ren);
  }
#endif
  return kExitUsage;
}
