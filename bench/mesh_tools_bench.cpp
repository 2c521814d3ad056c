// Google Benchmark programs for the modelling tools: one drag step (mesh/modelling
// drag_to with its split/collapse clean-up, then the incremental state hash) touching
// about 2,000 faces on spheres of 20k, 80k and 320k faces, plus a sculpt step (with
// mesh/remesh tessellate) and the selection that starts a drag. Issue 3 target:
// p99 <= 1 ms per step, 320k no more than 1.5x the 20k figure.
// Run: imc-bench-mesh_tools --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <time.h>

#include "mesh/modelling.h"
#include "mesh/primitives.h"
#include "mesh/remesh.h"
#include "mesh/state_hash.h"

using namespace imc::mesh;

namespace {

// Thread CPU time next to wall time: the machine is shared, so wall percentiles also
// measure the scheduler.
double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// A unit sphere from make_primitive whose face count is close to `faces`
// (20 n^2 faces at frequency n; n = round(1.0515 * 1.12 / L)).
Mesh sphere_with(std::int64_t faces) {
  const double n = std::floor(std::sqrt(static_cast<double>(faces) / 20.0) + 0.5);
  TessellationParams p;
  p.edge_length = static_cast<float>(1.0515 * 1.12 / n);
  return std::move(make_primitive(Shape::sphere, 1.0f, {}, p).value());
}

// Selection radius of a cap holding about `faces` faces on the unit sphere.
float cap_radius(const Mesh& m, float faces) {
  return std::sqrt(4.0f * faces / static_cast<float>(m.face_count()));
}

struct Timings {
  std::vector<double> wall_us, cpu_us;
  void report(benchmark::State& state) {
    std::sort(wall_us.begin(), wall_us.end());
    std::sort(cpu_us.begin(), cpu_us.end());
    auto pct = [](const std::vector<double>& t, double q) {
      return t.empty() ? 0.0
                       : t[std::min(t.size() - 1,
                                    static_cast<std::size_t>(q * static_cast<double>(t.size())))];
    };
    state.counters["p50_us"] = pct(wall_us, 0.50);
    state.counters["p99_us"] = pct(wall_us, 0.99);
    state.counters["max_us"] = wall_us.empty() ? 0.0 : wall_us.back();
    state.counters["cpu_p50_us"] = pct(cpu_us, 0.50);
    state.counters["cpu_p99_us"] = pct(cpu_us, 0.99);
  }
};

template <class F>
void timed(Timings& t, F&& f) {
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = cpu_us();
  f();
  t.cpu_us.push_back(cpu_us() - c0);
  t.wall_us.push_back(
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - w0).count());
}

// Drags of 16 steps out along the normal and 16 back, each at a new spot; every
// timed iteration is one step: drag_to + clean-up + state hash.
void BM_DragStep(benchmark::State& state) {
  Mesh m = sphere_with(state.range(0));
  const float l = m.params().edge_length;
  const float step = static_cast<float>(state.range(1)) / 100.0f * l;
  const float radius = cap_radius(m, 2000.0f);
  (void)state_hash(m);
  const LocalTessellation cleanup = drag_step_cleanup();
  DragSelection sel;
  Timings t;
  std::uint64_t selected = 0, events = 0;
  std::uint32_t i = 0, spot = 0;
  glm::vec3 normal(0.0f);
  for (auto _ : state) {
    const std::uint32_t phase = i++ % 32;
    if (phase == 0) {
      state.PauseTiming();
      VertexId centre((spot++ * 7919u) % m.vertex_slots());
      while (!m.is_live(centre)) centre = VertexId((centre.idx + 1) % m.vertex_slots());
      sel = std::move(select_for_drag(m, centre, radius).value());
      normal = glm::normalize(m.position(centre));
      state.ResumeTiming();
    }
    const float k = static_cast<float>(phase < 16 ? phase + 1 : 31 - phase);
    timed(t, [&] {
      auto st = drag_to(m, sel, normal * (k * step), cleanup);
      benchmark::DoNotOptimize(state_hash(m));
      selected += st->selected;
      events += st->events;
    });
  }
  t.report(state);
  const double n = static_cast<double>(std::max<std::size_t>(1, t.wall_us.size()));
  state.counters["faces"] = static_cast<double>(m.face_count());
  state.counters["selected_vertices"] = static_cast<double>(selected) / n;
  state.counters["events_per_step"] = static_cast<double>(events) / n;
}
// Args: faces, drag step in % of L (40: slow, no topology change; 150: fast).
BENCHMARK(BM_DragStep)
    ->ArgsProduct({{20000, 80000, 320000}, {40, 150}})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(640);

// One sculpt step (re-selection, normals, move, mesh/remesh tessellate) + state hash,
// pushing out and pulling back in turns at eight spots.
void BM_SculptStep(benchmark::State& state) {
  Mesh m = sphere_with(state.range(0));
  const float l = m.params().edge_length;
  const float radius = cap_radius(m, 2000.0f);
  (void)state_hash(m);
  const LocalTessellation cleanup = [](Mesh& mesh, std::span<const VertexId> region,
                                       std::vector<VertexEvent>&) {
    (void)tessellate(mesh, region);
  };
  Timings t;
  std::uint32_t i = 0;
  for (auto _ : state) {
    const VertexId centre(((i / 2) % 8) * 1000u % m.vertex_slots());
    const float amount = (i++ % 2 == 0 ? 0.4f : -0.4f) * l;
    if (!m.is_live(centre)) continue;
    timed(t, [&] {
      (void)sculpt(m, centre, radius, amount, cleanup);
      benchmark::DoNotOptimize(state_hash(m));
    });
  }
  t.report(state);
  state.counters["faces"] = static_cast<double>(m.face_count());
}
BENCHMARK(BM_SculptStep)
    ->Arg(20000)
    ->Arg(80000)
    ->Arg(320000)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(400);

// Starting a drag: the breadth-first selection of ~2,000 faces.
void BM_SelectForDrag(benchmark::State& state) {
  const Mesh m = sphere_with(state.range(0));
  const float radius = cap_radius(m, 2000.0f);
  std::uint32_t i = 0;
  for (auto _ : state) {
    auto sel = select_for_drag(m, VertexId((i++ * 7919u) % m.vertex_slots()), radius);
    benchmark::DoNotOptimize(sel->vertices.data());
  }
  state.counters["faces"] = static_cast<double>(m.face_count());
}
BENCHMARK(BM_SelectForDrag)->Arg(20000)->Arg(320000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
