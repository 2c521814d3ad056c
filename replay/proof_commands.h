// imc-replay's in-process proofs: run (the master and N replicas with seeded jitter,
// every applied command's hash compared) and fuzz (many jitter seeds, optionally with
// injected divergences that must each be caught), called by replay/cli after CLI11
// parsed the options. Each writes its report (text or one JSON object) to `out`, logs
// errors (replay/log.h) and returns the process exit status. Single-threaded.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "replay/harness.h"

namespace imc::replay {

struct RunOptions {
  std::string capture_path;
  std::uint32_t replicas = 8;
  std::uint64_t jitter_seed = 1;
  bool json = false;
  double seconds = 0.0;       // > 0: only the capture's events before this time (a leading slice)
  bool progress_bar = false;  // draw a progress bar on `out` while running (a terminal)
};
int run(const RunOptions& o, std::FILE* out);

struct FuzzOptions {
  std::string capture_path;
  std::uint64_t seeds = 20;
  std::uint64_t first_seed = 1;
  double inject_rate = 0.0;  // probability per replica frame
  std::uint32_t replicas = 8;
  std::uint64_t min_injections = 0;  // fail when fewer were made (a CI budget check)
  bool json = false;
};
int fuzz(const FuzzOptions& o, std::FILE* out);

// The reports run prints: text lines or one JSON object (with the newline).
[[nodiscard]] std::string run_report_text(const HarnessReport& r, const std::string& path);
[[nodiscard]] std::string run_report_json(const HarnessReport& r, const std::string& path);

// What fuzz adds up over its seeds.
struct FuzzSummary {
  std::uint64_t seeds = 0;
  std::uint64_t injections = 0, detections = 0, resyncs = 0, misses = 0, false_alarms = 0;
  std::uint64_t failed_seeds = 0;  // not ending identical, or an injection not caught
  std::uint64_t comparisons = 0;
  std::optional<std::uint64_t> first_failed_seed;
  // Adds one seed's report; true when that seed failed.
  bool add(std::uint64_t seed, const HarnessReport& r);
};
[[nodiscard]] std::string fuzz_report_text(const FuzzSummary& s, const FuzzOptions& o);
[[nodiscard]] std::string fuzz_report_json(const FuzzSummary& s, const FuzzOptions& o);

}  // namespace imc::replay
