// Google Benchmark programs for the replicated engine core: Scene::apply of a drag
// ACTION on an ~80k-face sphere (validation incl. the pre-state hash, the drag step
// with its clean-up, and the post-apply hash, as a replica runs it), and snapshot
// encode (cold, and warm through the master's SnapshotEncoder) / restore (inflate,
// from_bytes, verify) with bytes per face at ~80k and ~320k faces.
// Run: imc-bench-replica_apply --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <time.h>

#include "bench/engine_fixtures.h"
#include "protocol/snapshot_blob.h"
#include "replica/scene.h"

using namespace imc;
using namespace imc::protocol;
using imc::bench::percentile;
using imc::bench::sphere;
using imc::bench::stamp;

namespace {

double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

void BM_ApplyDragAction(benchmark::State& state) {
  replica::Scene master = sphere(state.range(0));
  replica::Scene replica = replica::Scene::from_bytes(master.to_bytes()).value();
  const std::uint32_t v = 0;  // an icosahedron corner
  const float radius = 0.08f;
  (void)replica.apply(stamp(
      master, Action{.button = 1, .radius = radius, .vertex_id = v, .phase = DragPhase::begin}));
  std::vector<double> wall, cpu;
  std::uint64_t step = 0;
  for (auto _ : state) {
    ++step;
    const float d =
        0.002f * static_cast<float>(step % 20 < 10 ? step % 20 : 20 - step % 20);  // back and forth
    state.PauseTiming();
    const Command c = stamp(master, Action{.button = 1,
                                           .radius = radius,
                                           .vertex_id = v,
                                           .phase = DragPhase::move,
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

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SnapshotContents contents_of(const replica::Scene& s) {
  return {s.last_seq(), s.hash(), s.to_bytes()};
}

Bytes blob_of(const replica::Scene& s) {
  const SnapshotContents c = contents_of(s);
  return encode_snapshot(c, 1, replica::Scene::snapshot_sections(c.raw));
}

// The sphere with every vertex moved along its radius by up to +-1% of it (a fixed
// pseudo-random sequence): positions with a scan's full-mantissa noise, which the
// icosphere's exact subdivision points lack (its snapshot compresses far better).
replica::Scene noisy_sphere(std::int64_t faces) {
  replica::Scene s = sphere(faces);
  mesh::Mesh& m = s.mutable_mesh_for_corruption();
  const glm::vec3 centre{0, 1.1f, -0.3f};
  std::uint64_t x = 88172645463325252ull;
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
    const mesh::VertexId id(v);
    if (!m.is_live(id)) continue;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const float k = 1.0f + 0.02f * (static_cast<float>(x >> 40) / 16777216.0f - 0.5f);
    m.set_position(id, centre + (m.position(id) - centre) * k);
  }
  return s;
}

replica::Scene bench_scene(const benchmark::State& state) {
  return state.range(1) != 0 ? noisy_sphere(state.range(0)) : sphere(state.range(0));
}

// Cold encode: canonical bytes + every segment deflated (the first snapshot of a session).
// Arguments: faces, noisy (0: the sphere, 1: noisy_sphere).
void BM_SnapshotEncode(benchmark::State& state) {
  const replica::Scene s = bench_scene(state);
  std::size_t bytes = 0, raw = 0;
  double to_bytes_ms = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const SnapshotContents c = contents_of(s);
    to_bytes_ms += ms_since(t0);
    const Bytes blob = encode_snapshot(c, 1, replica::Scene::snapshot_sections(c.raw));
    bytes = blob.size();
    raw = c.raw.size();
    benchmark::DoNotOptimize(blob.data());
  }
  const double faces = s.mesh().face_count();
  state.counters["faces"] = faces;
  state.counters["to_bytes_ms"] = to_bytes_ms / static_cast<double>(state.iterations());
  state.counters["blob_bytes"] = static_cast<double>(bytes);
  state.counters["blob_bytes_per_face"] = static_cast<double>(bytes) / faces;
  state.counters["raw_bytes_per_face"] = static_cast<double>(raw) / faces;
}
BENCHMARK(BM_SnapshotEncode)
    ->ArgsProduct({{80000, 320000, 1000000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// Warm encode, as the master's SnapshotEncoder runs in a session: between two
// snapshots a drag step moved the vertices around one corner (~2k vertices).
void BM_SnapshotEncodeWarm(benchmark::State& state) {
  replica::Scene s = sphere(state.range(0));
  SnapshotEncoder encoder;
  const SnapshotContents first = contents_of(s);
  (void)encoder.encode(first, replica::Scene::snapshot_sections(first.raw));
  const float radius = 0.08f;
  (void)stamp(s, Action{.button = 1, .radius = radius, .vertex_id = 0, .phase = DragPhase::begin});
  std::uint64_t step = 0, encoded = 0, reused = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ++step;
    const float d = 0.002f * static_cast<float>(step % 20 < 10 ? step % 20 : 20 - step % 20);
    (void)stamp(s, Action{.button = 1,
                          .radius = radius,
                          .vertex_id = 0,
                          .phase = DragPhase::move,
                          .drag_displacement = {0, d, d}});
    state.ResumeTiming();
    const SnapshotContents c = contents_of(s);
    const Bytes blob = encoder.encode(c, replica::Scene::snapshot_sections(c.raw));
    encoded += encoder.last_stats().segments_encoded;
    reused += encoder.last_stats().segments_reused;
    benchmark::DoNotOptimize(blob.data());
  }
  state.counters["faces"] = s.mesh().face_count();
  state.counters["segments_encoded"] =
      static_cast<double>(encoded) / static_cast<double>(state.iterations());
  state.counters["segments_reused"] =
      static_cast<double>(reused) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SnapshotEncodeWarm)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond);

// Restore as ReplicaCore::restore does it: decode + inflate into the kept raw buffer,
// Scene::from_bytes into the spare Scene's memory (decode, structure check, hash
// chunks from the bytes), then the hash check; the replaced Scene becomes the spare.
void BM_SnapshotRestore(benchmark::State& state) {
  const replica::Scene s = bench_scene(state);
  const Bytes blob = blob_of(s);
  SnapshotContents buffer;
  replica::Scene current, spare;
  double inflate_ms = 0, from_bytes_ms = 0, verify_ms = 0;
  std::vector<double> total_ms;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    auto t0 = start;
    const imc::base::Status decoded = decode_snapshot_into(blob, Limits{}, buffer);
    inflate_ms += ms_since(t0);
    if (!decoded) {
      state.SkipWithError(decoded.error().message().c_str());
      break;
    }
    t0 = std::chrono::steady_clock::now();
    auto restored = replica::Scene::from_bytes(buffer.raw, std::move(spare));
    from_bytes_ms += ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    const bool verified = restored && restored.value().hash() == buffer.state_hash;
    verify_ms += ms_since(t0);
    if (!verified) {
      state.SkipWithError("restore failed");
      break;
    }
    std::swap(current, restored.value());
    spare = std::move(restored.value());
    benchmark::DoNotOptimize(current.last_seq());
    total_ms.push_back(ms_since(start));
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["faces"] = s.mesh().face_count();
  state.counters["blob_bytes_per_face"] = static_cast<double>(blob.size()) / s.mesh().face_count();
  state.counters["inflate_ms"] = inflate_ms / n;
  state.counters["from_bytes_ms"] = from_bytes_ms / n;
  state.counters["verify_ms"] = verify_ms / n;
  // The first two restores find no spare memory yet (cold: fresh pages); later ones reuse it.
  state.counters["p50_ms"] = percentile(total_ms, 0.5);
  state.counters["first_ms"] = total_ms.empty() ? 0 : total_ms.front();
}
BENCHMARK(BM_SnapshotRestore)
    ->ArgsProduct({{80000, 320000, 1000000}, {0, 1}})
    ->Iterations(12)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
