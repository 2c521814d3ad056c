// Google Benchmark programs for undo and redo (replica/undo_history.h): Scene::apply of
// UNDO and REDO (validation with the pre-state hash, the swap, the post-apply hash, as a
// replica runs it) of a drag touching ~2,000 faces and of Reset Mesh on a ~320k-face
// sphere, the memory each undo step takes (its bytes in the snapshot), and snapshot size,
// encode and restore time with a full history against the same Scene without one (the
// bytes today's format 1 writes).
// Run: imc-bench-replica_undo --benchmark_format=json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "bench/engine_fixtures.h"
#include "protocol/bytes.h"
#include "protocol/snapshot_blob.h"
#include "replica/scene.h"

using namespace imc;
using namespace imc::protocol;
using imc::bench::percentile;
using imc::bench::sphere;
using imc::bench::stamp;

namespace {

double us_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

// One drag edit at vertex `v`: begin, three moves, end (the drag's clean-up included).
// The moves name no vertex (the drag's clean-up may collapse the one it began at).
void drag(replica::Scene& s, std::uint32_t v, float radius, float d) {
  (void)stamp(s, Action{.button = 1, .radius = radius, .vertex_id = v, .phase = DragPhase::begin});
  for (int i = 1; i <= 4; ++i) {
    (void)stamp(s, Action{.button = 1,
                          .radius = radius,
                          .vertex_id = kNoVertex,
                          .phase = i == 4 ? DragPhase::end : DragPhase::move,
                          .drag_displacement = {0, d * static_cast<float>(i), 0}});
  }
}

// The faces an edit touched: every live face around a vertex or half-edge it recorded,
// or whose own record it recorded.
double faces_touched(const replica::Scene& s, const replica::Edit& e) {
  const mesh::Mesh& m = s.mesh();
  std::vector<std::uint8_t> seen(m.face_slots(), 0);
  auto mark = [&](mesh::FaceId f) {
    if (f.is_valid() && f.idx < seen.size() && m.is_live(f)) seen[f.idx] = 1;
  };
  for (std::uint32_t v : e.patch.vertices.ids) {
    if (m.is_live(mesh::VertexId(v))) {
      for (mesh::FaceId f : m.adjacent_faces(mesh::VertexId(v))) mark(f);
    }
  }
  for (std::uint32_t h : e.patch.halfedges.ids) {
    if (m.is_live(mesh::HalfEdgeId(h))) mark(m.face(mesh::HalfEdgeId(h)));
  }
  for (std::uint32_t f : e.patch.faces.ids) mark(mesh::FaceId(f));
  double n = 0;
  for (std::uint8_t x : seen) n += x;
  return n;
}

// Times UNDO then REDO of the newest edit of `master` on a replica restored from it,
// `rounds` times; reports p50 / p99 of each.
void undo_redo(benchmark::State& state, replica::Scene& master) {
  replica::Scene replica = replica::Scene::from_bytes(master.to_bytes()).value();
  std::vector<double> undo_us, redo_us;
  for (auto _ : state) {
    for (const bool is_undo : {true, false}) {
      state.PauseTiming();
      const Command c = is_undo ? stamp(master, Undo{}) : stamp(master, Redo{});
      state.ResumeTiming();
      const auto t0 = std::chrono::steady_clock::now();
      const bool ok = replica.apply(c).ok();
      const std::uint64_t h = replica.hash();
      (is_undo ? undo_us : redo_us).push_back(us_since(t0));
      benchmark::DoNotOptimize(h);
      if (!ok) state.SkipWithError("replica rejected UNDO / REDO");
    }
  }
  if (replica.hash() != master.hash()) state.SkipWithError("replica differs");
  const replica::Edit& e = master.history().undo_edits().back();
  state.counters["faces"] = master.mesh().face_count();
  state.counters["undo_p50_us"] = percentile(undo_us, 0.5);
  state.counters["undo_p99_us"] = percentile(undo_us, 0.99);
  state.counters["redo_p50_us"] = percentile(redo_us, 0.5);
  state.counters["redo_p99_us"] = percentile(redo_us, 0.99);
  state.counters["step_bytes"] = static_cast<double>(e.size);  // memory of this undo step
  state.counters["faces_touched"] = e.mesh ? e.mesh->face_count() : faces_touched(master, e);
}

void BM_UndoRedoDrag(benchmark::State& state) {
  replica::Scene master = sphere(state.range(0));
  drag(master, 0, 0.045f, 0.004f);  // about 2,000 faces around an icosahedron corner
  undo_redo(state, master);
}
BENCHMARK(BM_UndoRedoDrag)->Arg(320000)->Unit(benchmark::kMicrosecond)->Iterations(300);

void BM_UndoRedoReset(benchmark::State& state) {
  replica::Scene master = sphere(state.range(0));
  drag(master, 0, 0.045f, 0.004f);
  (void)stamp(master, Reset{});
  undo_redo(state, master);
}
BENCHMARK(BM_UndoRedoReset)->Arg(320000)->Unit(benchmark::kMicrosecond)->Iterations(40);

// The bytes today's build writes for `s`: format 1, no history (header version 1, the
// history's length and section cut away).
Bytes without_history(const Bytes& v2) {
  const std::uint64_t history = load_u64(v2.data() + replica::kSceneHeaderBytes);
  const std::size_t tail = v2.size() - replica::kSceneHeaderBytesV2 - history;
  Bytes v1(replica::kSceneHeaderBytes + tail);
  std::copy_n(v2.begin(), replica::kSceneHeaderBytes, v1.begin());
  std::copy_n(v2.begin() + replica::kSceneHeaderBytesV2, tail,
              v1.begin() + replica::kSceneHeaderBytes);
  v1[4] = 1;
  return v1;
}

// Snapshot encode and restore of a ~320k-face Scene with a full history (120 drags of
// ~2,000 faces each all over the sphere, one Reset Mesh and the drags after it: as
// much as the 64 MiB budget keeps), against the same state without history.
void BM_SnapshotHistory(benchmark::State& state) {
  replica::Scene master = sphere(320000);
  auto live = [&](std::uint32_t from) {  // a live vertex at or after `from`
    const mesh::Mesh& m = master.mesh();
    for (std::uint32_t k = 0; k < m.vertex_slots(); ++k) {
      const mesh::VertexId v((from + k) % m.vertex_slots());
      if (m.is_live(v)) return v.idx;
    }
    return 0u;
  };
  for (std::uint32_t i = 0; i < 60; ++i) drag(master, live(i * 2663), 0.045f, 0.003f);
  (void)stamp(master, Reset{});
  for (std::uint32_t i = 0; i < 60; ++i) drag(master, live(i * 2741), 0.045f, 0.003f);
  const bool with = state.range(0) == 1;
  const Bytes raw = with ? master.to_bytes() : without_history(master.to_bytes());
  auto parsed = replica::Scene::from_bytes(raw);
  if (!parsed) {
    state.SkipWithError(parsed.error().message().c_str());
    return;
  }
  const SnapshotContents contents{master.last_seq(), parsed.value().hash(), raw};
  std::vector<double> encode_ms, restore_ms;
  Bytes blob;
  SnapshotContents buffer;
  replica::Scene spare;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    blob = encode_snapshot(contents, 1, replica::Scene::snapshot_sections(raw));
    encode_ms.push_back(us_since(t0) / 1000.0);
    t0 = std::chrono::steady_clock::now();
    const base::Status decoded = decode_snapshot_into(blob, Limits{}, buffer);
    auto restored = replica::Scene::from_bytes(buffer.raw, std::move(spare));
    const bool ok = decoded && restored && restored.value().hash() == contents.state_hash;
    restore_ms.push_back(us_since(t0) / 1000.0);
    if (!ok) {
      state.SkipWithError("restore failed");
      return;
    }
    spare = std::move(restored.value());
  }
  const replica::UndoHistory& h = master.history();
  state.counters["faces"] = master.mesh().face_count();
  state.counters["history"] = with ? 1 : 0;
  state.counters["edits"] = with ? static_cast<double>(h.undo_edits().size()) : 0;
  state.counters["history_bytes"] = with ? static_cast<double>(h.bytes()) : 0;
  state.counters["raw_bytes"] = static_cast<double>(raw.size());
  state.counters["blob_bytes"] = static_cast<double>(blob.size());
  state.counters["encode_ms"] = percentile(encode_ms, 0.5);
  state.counters["restore_ms"] = percentile(restore_ms, 0.5);
}
BENCHMARK(BM_SnapshotHistory)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
