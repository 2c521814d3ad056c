// imc-replay: captures and command logs — record a capture from a tracksim script,
// describe a file, print its hash chain, verify a capture against its expected hashes.
// CLI11 directly (no imc_app) so the core-only and mingw-w64 builds have it too.
#include <CLI/CLI.hpp>

#include "imc/version.h"
#include "replay/cli/commands.h"
#include "replay/cli/log.h"

using namespace imc::replay::cli;

int main(int argc, char** argv) {
  CLI::App app{"imc-replay: captures and command logs: record, info, hash chains, verify"};
  app.set_version_flag("--version", std::string("imc-replay ") + IMC_VERSION_STRING);
  std::string level = "info";
  std::string config_path;
  app.add_option("--log-level", level, "trace, debug, info, warn, error, critical, off")->capture_default_str();
  app.add_option("--config", config_path, "room configuration (TOML); default: the bundled one");
  app.require_subcommand(1);

  RecordOptions rec;
  auto* record = app.add_subcommand("record-script", "record a capture from an imc-tracksim script (no sockets)");
  record->add_option("script", rec.script_path, "the motion script")->required();
  record->add_option("--out", rec.out_path, "capture file to write")->required();
  record->add_option("--seconds", rec.seconds, "session length")->capture_default_str();
  record->add_option("--name", rec.name, "session name (default: the script's file name)");

  std::string info_path;
  bool info_json = false;
  auto* info_cmd = app.add_subcommand("info", "describe a capture or command log");
  info_cmd->add_option("file", info_path, "capture or command log")->required();
  info_cmd->add_flag("--json", info_json, "one JSON object");

  ChainOptions ch;
  auto* chain_cmd = app.add_subcommand("chain", "print the per-event / per-command hash chain");
  chain_cmd->add_option("file", ch.path, "capture or command log")->required();
  chain_cmd->add_flag("--input", ch.input, "the input chain of a capture (parsed tracking replies)");

  VerifyOptions ver;
  auto* verify_cmd = app.add_subcommand("verify", "replay a capture and compare with its expected hashes");
  verify_cmd->add_option("capture", ver.capture_path, "capture file")->required();
  verify_cmd->add_option("--hash", ver.hash_path, "expected hashes (default: NAME.hash beside NAME.capture)");
  verify_cmd->add_flag("--write", ver.write, "write the hash file from this replay instead");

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
  return kExitUsage;
}
