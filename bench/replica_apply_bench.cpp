// Google Benchmark programs for the replicated engine core: Scene::apply of a drag
// ACTION on an ~80k-face sphere (validation incl. the pre-state hash, the drag step
// with its clean-up, and the post-apply hash, as a replica runs it), and snapshot
// encode / restore (verify included) with bytes per face at ~80k and ~320k faces.
// Run: imc-bench-replica_apply --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <time.h>

#include "protocol/snapshot_blob.h"
#include "replica/scene.h"

using namespace imc;
using namespace imc::protocol;

namespace {

double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// Stamps and applies on the master, as MasterCore does.
Command stamp(replica::Scene& master, Command c) {
  set_check_data(c, master.last_seq() + 1, master.hash());
  if (auto* a = std::get_if<Action>(&c)) {
    const glm::vec3 p = master.mesh().position(mesh::VertexId(a->vertex_id));
    a->vertex_position = {p.x, p.y, p.z};
    a->vertex_degree = master.mesh().degree(mesh::VertexId(a->vertex_id));
  }
  if (!master.apply(c)) std::abort();
  return c;
}

// A sphere of radius 0.3 m whose icosphere frequency gives about `faces` faces
// (20 n^2 faces; mean edge about 1.05 r / n).
replica::Scene sphere(std::int64_t faces) {
  double n = 1;
  while (20.0 * n * n < static_cast<double>(faces)) n += 1;
  replica::Scene s;
  stamp(s, SetQuality{.edge_length_m = static_cast<float>(0.3 * 1.2 / n)});
  Create c;
  c.kind = ModellerKind::blob;
  c.shape = BlobShape::sphere;
  c.centre = {0, 1.1f, -0.3f};
  c.size_m = 0.3f;
  stamp(s, c);
  return s;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void BM_ApplyDragAction(benchmark::State& state) {
  replica::Scene master = sphere(state.range(0));
  replica::Scene replica = replica::Scene::from_bytes(master.to_bytes()).value();
  const std::uint32_t v = 0;  // an icosahedron corner
  const float radius = 0.08f;
  (void)replica.apply(stamp(master, Action{.button = 1, .radius = radius, .vertex_id = v, .phase = DragPhase::begin}));
  std::vector<double> wall, cpu;
  std::uint64_t step = 0;
  for (auto _ : state) {
    ++step;
    const float d = 0.002f * static_cast<float>(step % 20 < 10 ? step % 20 : 20 - step % 20);  // back and forth
    state.PauseTiming();
    const Command c = stamp(master, Action{.button = 1, .radius = radius, .vertex_id = v, .phase = DragPhase::move,
                                           .drag_displacement = {0, d, d}});
    state.ResumeTiming();
    const double c0 = cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = replica.apply(c).ok();
    const std::uint64_t h = replica.hash();
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(cpu_us() - c0);
    wall.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    benchmark::DoNotOptimize(h);
    if (!ok) state.SkipWithError("replica rejected the drag");
  }
  state.counters["faces"] = replica.mesh().face_count();
  state.counters["selected"] = static_cast<double>(replica.state().drag.selection.vertices.size());
  state.counters["p50_us"] = percentile(wall, 0.5);
  state.counters["p99_us"] = percentile(wall, 0.99);
  state.counters["cpu_p50_us"] = percentile(cpu, 0.5);
  state.counters["cpu_p99_us"] = percentile(cpu, 0.99);
}
BENCHMARK(BM_ApplyDragAction)->Arg(80000)->Unit(benchmark::kMicrosecond)->Iterations(400);

void BM_SnapshotEncode(benchmark::State& state) {
  const replica::Scene s = sphere(state.range(0));
  std::size_t bytes = 0, raw = 0;
  for (auto _ : state) {
    const Bytes r = s.to_bytes();
    const Bytes blob = encode_snapshot(SnapshotContents{s.last_seq(), s.hash(), r});
    bytes = blob.size();
    raw = r.size();
    benchmark::DoNotOptimize(blob.data());
  }
  const double faces = s.mesh().face_count();
  state.counters["faces"] = faces;
  state.counters["blob_bytes"] = static_cast<double>(bytes);
  state.counters["blob_bytes_per_face"] = static_cast<double>(bytes) / faces;
  state.counters["raw_bytes_per_face"] = static_cast<double>(raw) / faces;
}
BENCHMARK(BM_SnapshotEncode)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond);

void BM_SnapshotRestore(benchmark::State& state) {
  const replica::Scene s = sphere(state.range(0));
  const Bytes blob = encode_snapshot(SnapshotContents{s.last_seq(), s.hash(), s.to_bytes()});
  auto hasher = [](std::span<const std::uint8_t> raw) {
    auto h = replica::Scene::hash_of_bytes(raw);
    return h ? h.value() : 0;
  };
  for (auto _ : state) {
    auto contents = decode_snapshot(blob, Limits{}, hasher);
    if (!contents) {
      state.SkipWithError(contents.error().message().c_str());
      break;
    }
    auto restored = replica::Scene::from_bytes(contents.value().raw);
    if (!restored || restored.value().hash() != contents.value().state_hash) {
      state.SkipWithError("restore failed");
      break;
    }
    benchmark::DoNotOptimize(restored.value().last_seq());
  }
  state.counters["faces"] = s.mesh().face_count();
  state.counters["blob_bytes_per_face"] = static_cast<double>(blob.size()) / s.mesh().face_count();
}
BENCHMARK(BM_SnapshotRestore)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond);

// The parts of a restore: inflate + content hash check, then Scene::from_bytes alone.
void BM_SnapshotDecodeOnly(benchmark::State& state) {
  const replica::Scene s = sphere(state.range(0));
  const Bytes blob = encode_snapshot(SnapshotContents{s.last_seq(), s.hash(), s.to_bytes()});
  for (auto _ : state) {
    auto contents = decode_snapshot(blob, Limits{}, [](std::span<const std::uint8_t> raw) {
      auto h = replica::Scene::hash_of_bytes(raw);
      return h ? h.value() : 0;
    });
    benchmark::DoNotOptimize(contents.ok());
  }
}
BENCHMARK(BM_SnapshotDecodeOnly)->Arg(320000)->Unit(benchmark::kMillisecond);

void BM_SceneFromBytesOnly(benchmark::State& state) {
  const replica::Scene s = sphere(state.range(0));
  const Bytes raw = s.to_bytes();
  for (auto _ : state) {
    auto restored = replica::Scene::from_bytes(raw);
    benchmark::DoNotOptimize(restored.ok());
  }
}
BENCHMARK(BM_SceneFromBytesOnly)->Arg(320000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
