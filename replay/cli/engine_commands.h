// The subcommands that need the engine (master::MasterCore and replica::ReplicaCore):
// run (the nine-instance proof), fuzz (jitter seeds and injected divergences) and the
// master's command chain of a capture. Built only when imc_master exists.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace imc::replay::cli {

struct RunOptions {
  std::string capture_path;
  std::uint32_t replicas = 8;
  std::uint64_t jitter_seed = 1;
  bool json = false;
  double seconds = 0.0;  // > 0: only the capture's events before this time (a leading slice)
  // --processes: through the real programs (replay/processes/process_run.h).
  bool processes = false;
  double timeout_s = 600.0;
  std::string bin_dir;
  bool keep_logs = false;
  std::vector<std::string> replica_args;  // test-only
  std::string expect_hash;                // test-only
};
int run(const RunOptions& o);

struct FuzzOptions {
  std::string capture_path;
  std::uint64_t seeds = 20;  // IMC_FUZZ_SEEDS overrides when set
  std::uint64_t first_seed = 1;
  double inject_rate = 0.0;  // probability per replica frame
  std::uint32_t replicas = 8;
  std::uint64_t min_injections = 0;  // fail when fewer were made (a CI budget check)
  bool json = false;
};
int fuzz(const FuzzOptions& o);

// "seq N NAME 0x..." lines of the master's log for a capture, then
// "final seq=N hash=0x..." (the content hash) and, when asked for, "scene seq=N
// hash=0x..." (the Scene hash: with the undo history); false (message logged) when the
// capture cannot run.
bool master_chain_lines(const std::string& capture_path, std::vector<std::string>& lines,
                        std::string& final_line, int& status, std::string* scene_line = nullptr);
// The master's log for a capture as `chain --json` lines (replay/chain_json.h).
bool master_chain_json(const std::string& capture_path, std::vector<std::string>& lines,
                       int& status);

}  // namespace imc::replay::cli
