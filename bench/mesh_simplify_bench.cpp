// Google Benchmark for imc-mesh simplify (mesh/simplify.h, issue 14 item 5): colour
// quadrics against the plain quadric, each to 10% of the faces, on
//   mesh 0  a 0.3 m sphere at L = 10 mm (24,500 faces) painted in 0.1 m stripes
//           across y (dark green / yellow), no noise;
//   mesh 1  the scan-like sphere: L = 3.5 mm (204,020 faces), every vertex moved
//           radially by a fixed pseudo-random share of +-L/4, the same stripes;
//   mesh 2  a level-8 icosphere (1,310,720 faces, L ~ 1.4 mm), noise and stripes alike.
// The time is simplify() alone (the copy of the input is outside the timing). After
// the runs the counters give the result's faces and its error against the input
// (mesh/surface_compare.h, 200,000 area-uniform samples per surface plus all
// vertices): the sampled symmetric Hausdorff distance over the bounding-box diagonal,
// the mean sample distance over it, and the RMS / max RGB difference at the input's
// samples (channels in [0, 1]).
// Run: imc-bench-mesh_simplify --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "mesh/primitives.h"
#include "mesh/simplify.h"
#include "mesh/surface_compare.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

void paint_stripes(Mesh& m) {
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    const int band = static_cast<int>(std::floor((m.position(v).y + 1.0f) / 0.1f));
    m.set_color(
        v, band % 2 ? glm::vec4(0.95f, 0.95f, 0.15f, 1.0f) : glm::vec4(0.1f, 0.45f, 0.1f, 1.0f));
  }
}

void roughen(Mesh& m, float amplitude_m) {
  std::uint32_t s = 12345;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    s = s * 1664525u + 1013904223u;
    const float r = static_cast<float>(s >> 8) / 16777216.0f - 0.5f;  // [-0.5, 0.5)
    const glm::vec3 p = m.position(v);
    m.set_position(v, p * (1.0f + 2.0f * amplitude_m * r / glm::length(p)));
  }
}

Mesh make_input(std::int64_t which) {
  Mesh m;
  if (which == 2) {
    m = fixtures::icosphere(8, 0.3f);
    roughen(m, 0.25f * 0.0014f);
  } else {
    TessellationParams params;
    params.edge_length = which == 1 ? 0.0035f : 0.01f;
    auto made = make_primitive(Shape::sphere, 0.3f, glm::vec3(0.0f), params);
    if (!made) std::abort();
    m = std::move(*made);
    if (which == 1) roughen(m, 0.25f * 0.0035f);
  }
  paint_stripes(m);
  return m;
}

const Mesh& input(std::int64_t which) {
  static std::map<std::int64_t, Mesh> cache;
  auto it = cache.find(which);
  if (it == cache.end()) it = cache.emplace(which, make_input(which)).first;
  return it->second;
}

void BM_Simplify(benchmark::State& state) {
  const Mesh& in = input(state.range(0));
  const bool color = state.range(1) != 0;
  SimplifyOptions o;
  o.target_faces = in.face_count() / 10;
  o.use_color = color;
  Mesh out;
  for (auto _ : state) {
    state.PauseTiming();
    out = in;
    state.ResumeTiming();
    auto st = simplify(out, o);
    if (!st || !st->target_reached) state.SkipWithError("simplify did not reach the target");
    benchmark::DoNotOptimize(out);
  }
  const SurfaceComparison c = compare_surfaces(in, out, 200000);
  state.counters["faces_in"] = in.face_count();
  state.counters["faces_out"] = out.face_count();
  state.counters["hausdorff_of_diagonal"] = c.hausdorff_of_diagonal;
  state.counters["mean_distance_of_diagonal"] =
      c.hausdorff > 0.0 ? c.mean_distance * c.hausdorff_of_diagonal / c.hausdorff : 0.0;
  state.counters["color_rms"] = c.color_rms;
  state.counters["color_max"] = c.color_max;
  state.SetLabel(color ? "colour quadric" : "plain quadric");
}
BENCHMARK(BM_Simplify)
    ->ArgNames({"mesh", "color"})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Simplify)
    ->ArgNames({"mesh", "color"})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({2, 1})
    ->Args({2, 0})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
