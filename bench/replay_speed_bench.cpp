// Replay speed of the nine-instance harness (master logic + 8 replicas, seeded
// jitter) as a multiple of real time, per bundled capture, and fuzz seeds per minute
// (with injections). Run: imc-bench-replay_speed --benchmark_format=json
// from the repository root, or with IMC_CAPTURE_DIR naming the captures folder
// (the target: >= 30x real time on the longest capture, two cores).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "master/master_replay.h"
#include "record/capture.h"
#include "record/file_io.h"
#include "replay/harness.h"

namespace {

using namespace imc::record;
using namespace imc::replay;
using imc::master::run_master;

Capture load(const std::string& name) {
  const char* dir = std::getenv("IMC_CAPTURE_DIR");
  auto bytes = read_file(std::string(dir && *dir ? dir : "captures") + "/" + name + ".capture");
  if (!bytes) return {};
  return read_capture(bytes.value()).capture;
}

void replay_nine(benchmark::State& state, const std::string& name, std::uint32_t inject_ppm) {
  const Capture capture = load(name);
  if (capture.events.empty()) {
    state.SkipWithError(("cannot read captures/" + name + ".capture").c_str());
    return;
  }
  const double capture_s = static_cast<double>(capture.events.back().time_us) / 1e6;
  std::uint64_t seed = 1;
  std::uint64_t commands = 0;
  for (auto _ : state) {
    HarnessOptions o;
    o.replicas = 8;
    o.jitter_seed = seed++;
    o.inject_ppm = inject_ppm;
    auto report = run_harness(capture, o);
    if (!report || !report.value().identical()) {
      state.SkipWithError("replay did not end 9/9 identical");
      return;
    }
    commands = report.value().commands;
    benchmark::DoNotOptimize(report.value().master_hash);
  }
  state.counters["capture_s"] = capture_s;
  state.counters["commands"] = static_cast<double>(commands);
  // Capture seconds replayed per wall second: the multiple of real time.
  state.counters["x_realtime"] = benchmark::Counter(
      capture_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  // Seeds (whole runs) per minute.
  state.counters["seeds_per_min"] = benchmark::Counter(
      60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(replay_nine, blob_animal, std::string("blob_animal"), 0u)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(replay_nine, landscape_paint, std::string("landscape_paint"), 0u)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(replay_nine, pipe_sketch, std::string("pipe_sketch"), 0u)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(replay_nine, mixed_session, std::string("mixed_session"), 0u)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Fuzzing: the same with injected faults (probability 0.0003 per replica frame).
BENCHMARK_CAPTURE(replay_nine, fuzz_pipe_sketch, std::string("pipe_sketch"), 300u)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
