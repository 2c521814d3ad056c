// Google Benchmark programs for the mesh core: a drag-like local edit with its
// tessellation clean-up and state hash at 20k / 80k / 320k faces (p50/p99 counters),
// global remesh of a level-6 icosphere, full hash throughput and per-action hash cost.
// Run: imc-bench-mesh_core --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <time.h>

#include "mesh/remesh.h"
#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/surface_projector.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

// Thread CPU time: the build machine is shared, so wall-clock percentiles mostly
// measure the scheduler; both are reported.
double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

std::uint32_t level_for_faces(std::int64_t faces) {
  std::uint32_t level = 0;
  while (20ll << (2 * level) < faces) ++level;
  return level;
}

double mean_edge_length(const Mesh& m) {
  double sum = 0;
  std::uint64_t n = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (!m.is_live(h)) continue;
    sum += glm::length(m.position(m.target(h)) - m.position(m.origin(h)));
    ++n;
  }
  return sum / static_cast<double>(n);
}

// Local displacement: vertices reached from `start` through vertices within `radius`
// move by offset * (1 - d^2/r^2)^2. The walk is local (stamp array reused), so its
// cost does not depend on the mesh size.
class Dragger {
 public:
  std::vector<VertexId> drag(Mesh& m, VertexId start, float radius, glm::vec3 offset) {
    if (stamp_.size() < m.vertex_slots()) stamp_.resize(m.vertex_slots() + 1024, 0);
    ++epoch_;
    const glm::vec3 c = m.position(start);
    const float r2 = radius * radius;
    std::vector<VertexId> queue{start}, moved;
    stamp_[start.idx] = epoch_;
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const VertexId v = queue[i];
      const glm::vec3 d = m.position(v) - c;
      const float d2 = glm::dot(d, d);
      if (d2 >= r2) continue;
      moved.push_back(v);
      m.for_each_neighbor(v, [&](VertexId w) {
        if (stamp_[w.idx] != epoch_) {
          stamp_[w.idx] = epoch_;
          queue.push_back(w);
        }
      });
    }
    std::sort(moved.begin(), moved.end());
    for (VertexId v : moved) {
      const glm::vec3 d = m.position(v) - c;
      const float w = 1.0f - glm::dot(d, d) / r2;
      m.set_position(v, m.position(v) + offset * (w * w));
    }
    return moved;
  }

 private:
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

void BM_DragEdit(benchmark::State& state) {
  const std::int64_t faces = state.range(0);
  const float step_share = static_cast<float>(state.range(1)) / 100.0f;  // of L
  Mesh m = fixtures::icosphere(level_for_faces(faces));
  TessellationParams p = m.params();
  p.edge_length = static_cast<float>(mean_edge_length(m));
  m.set_params(p);
  (void)remesh(m, p.edge_length, 1);  // start from a mesh already in band
  (void)state_hash(m);
  // A cap of ~2,000 faces on the unit sphere: area share r^2/4 of the faces.
  const float radius = std::sqrt(4.0f * 2000.0f / static_cast<float>(m.face_count()));
  const float step = step_share * p.edge_length;
  Dragger dragger;
  std::vector<double> times_us, cpu_times_us;
  std::uint64_t touched = 0, ops = 0;
  std::uint32_t i = 0;
  for (auto _ : state) {
    // Eight spots, pushed out then pulled back, so the mesh stays stationary.
    const VertexId centre(static_cast<std::uint32_t>((i / 2) % 8) * 1000u % m.vertex_slots());
    const float sign = (i % 2 == 0) ? 1.0f : -1.0f;
    ++i;
    if (!m.is_live(centre)) continue;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_us();
    const glm::vec3 n = glm::normalize(m.position(centre));
    const auto moved = dragger.drag(m, centre, radius, n * (sign * step));
    const TessellationStats s = tessellate(m, moved);
    benchmark::DoNotOptimize(state_hash(m));
    const auto t1 = std::chrono::steady_clock::now();
    cpu_times_us.push_back(cpu_us() - c0);
    times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    touched += moved.size();
    ops += s.splits + s.collapses + s.flips;
  }
  std::sort(times_us.begin(), times_us.end());
  std::sort(cpu_times_us.begin(), cpu_times_us.end());
  auto pct_of = [](const std::vector<double>& t, double q) {
    return t.empty() ? 0.0
                     : t[std::min(t.size() - 1,
                                  static_cast<std::size_t>(q * static_cast<double>(t.size())))];
  };
  auto pct = [&](double q) { return pct_of(times_us, q); };
  state.counters["faces"] = static_cast<double>(m.face_count());
  state.counters["moved_vertices"] =
      static_cast<double>(touched) / static_cast<double>(std::max<std::size_t>(1, times_us.size()));
  state.counters["topology_ops"] =
      static_cast<double>(ops) / static_cast<double>(std::max<std::size_t>(1, times_us.size()));
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = times_us.empty() ? 0.0 : times_us.back();
  state.counters["cpu_p50_us"] = pct_of(cpu_times_us, 0.50);
  state.counters["cpu_p99_us"] = pct_of(cpu_times_us, 0.99);
}
// Args: faces, step of the drag in % of L (40: a slow drag with no topology change;
// 150: a fast one; 1000: a violent one where every edit splits on the way out and
// collapses on the way back).
BENCHMARK(BM_DragEdit)
    ->ArgsProduct({{20000, 80000, 320000}, {40, 150, 1000}})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(400);

void BM_GlobalRemesh(benchmark::State& state) {
  const float l = static_cast<float>(state.range(0)) * 1e-5f;
  RemeshOptions o;
  o.project = state.range(1) != 0;
  const Mesh base = fixtures::icosphere(6);
  Mesh m;
  for (auto _ : state) {
    state.PauseTiming();
    m = base;
    state.ResumeTiming();
    (void)remesh(m, l, 3, o);  // with projection: includes building the input's grid
  }
  state.counters["input_faces"] = static_cast<double>(base.face_count());
  state.counters["faces"] = static_cast<double>(m.face_count());
  state.counters["share_in_band"] = edge_length_share(m, 0.8f, 4.0f / 3.0f);
  state.counters["edge_length"] = l;
  // Distance of the output vertices to the input triangles (not timed).
  const SurfaceDistance d = distance_to_surface(m, SurfaceProjector(base));
  state.counters["dist_max"] = d.max;
  state.counters["dist_mean"] = d.mean;
}
// 1250 -> L = 0.0125 on the unit sphere, about 190k faces after remeshing; second
// argument: projection onto the input after each round (1, the default) or not (0).
BENCHMARK(BM_GlobalRemesh)
    ->Args({1250, 1})
    ->Args({1250, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_FullStateHash(benchmark::State& state) {
  const Mesh m = fixtures::icosphere(level_for_faces(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(full_state_hash(m));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(serialized_size(m)));
  state.counters["faces"] = static_cast<double>(m.face_count());
}
BENCHMARK(BM_FullStateHash)->Arg(320000)->Unit(benchmark::kMillisecond);

void BM_Serialize(benchmark::State& state) {
  const Mesh m = fixtures::icosphere(level_for_faces(state.range(0)));
  std::vector<std::uint8_t> buf;
  for (auto _ : state) {
    serialize_into(m, buf);
    benchmark::DoNotOptimize(buf.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(buf.size()));
}
BENCHMARK(BM_Serialize)->Arg(320000)->Unit(benchmark::kMillisecond);

void BM_HashOfBytes(benchmark::State& state) {
  const auto bytes = serialize(fixtures::icosphere(level_for_faces(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(hash_of_bytes(bytes).value());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_HashOfBytes)->Arg(320000)->Unit(benchmark::kMillisecond);

// Per-action hash cost: one vertex moved, then the incremental state hash.
void BM_ActionHash(benchmark::State& state) {
  Mesh m = fixtures::icosphere(level_for_faces(state.range(0)));
  (void)state_hash(m);
  std::uint32_t i = 0;
  for (auto _ : state) {
    const VertexId v((i++ * 7919u) % m.vertex_slots());
    m.set_position(v, m.position(v) * 1.0000001f);
    benchmark::DoNotOptimize(state_hash(m));
  }
  state.counters["faces"] = static_cast<double>(m.face_count());
}
BENCHMARK(BM_ActionHash)->Arg(20000)->Arg(320000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
