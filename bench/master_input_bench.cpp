// Google Benchmark program for the master's input-to-command path: one 50 Hz input
// frame of a drag on an ~80k-face sphere (spotlight pick, check data, Scene::apply,
// log append), and a frame with no button pressed (pick only).
// Run: imc-bench-master_input --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "master/master_core.h"

using namespace imc;
using namespace imc::protocol;

namespace {

master::MasterCore sphere_master(std::int64_t faces) {
  double n = 1;
  while (20.0 * n * n < static_cast<double>(faces)) n += 1;
  master::MasterOptions o;
  o.quality_edge_length_m = static_cast<float>(0.3 * 1.2 / n);
  master::MasterCore m(o);
  m.start();
  Create c;
  c.kind = ModellerKind::blob;
  c.shape = BlobShape::sphere;
  c.centre = {0.0f, 1.1f, -0.3f};
  c.size_m = 0.3f;
  if (!m.submit(c)) std::abort();
  return m;
}

master::InputFrame frame(std::uint64_t i, bool trigger) {
  master::InputFrame f;
  f.timestamp_us = 1'000'000 + i * 20'000;
  f.glasses.position = {0.0, 1.5, 0.7};
  const double wiggle = 0.002 * static_cast<double>(i % 20 < 10 ? i % 20 : 20 - i % 20);
  f.joystick.position = {0.0, 1.3 + wiggle, 0.3};
  f.buttons.trigger = trigger ? 1.0 : 0.0;
  return f;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void run(benchmark::State& state, bool trigger) {
  master::MasterCore m = sphere_master(state.range(0));
  std::uint64_t i = 0;
  std::vector<double> us;
  std::size_t commands = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto out = m.on_input(frame(++i, trigger));
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    commands += out.size();
  }
  state.counters["faces"] = m.scene().mesh().face_count();
  state.counters["commands_per_frame"] =
      static_cast<double>(commands) / static_cast<double>(us.size());
  state.counters["p50_us"] = percentile(us, 0.5);
  state.counters["p99_us"] = percentile(us, 0.99);
}

void BM_DragFrame(benchmark::State& state) {
  run(state, true);
}
void BM_IdleFrame(benchmark::State& state) {
  run(state, false);
}
BENCHMARK(BM_DragFrame)->Arg(80000)->Unit(benchmark::kMicrosecond)->Iterations(400);
BENCHMARK(BM_IdleFrame)->Arg(80000)->Unit(benchmark::kMicrosecond)->Iterations(400);

}  // namespace

BENCHMARK_MAIN();
