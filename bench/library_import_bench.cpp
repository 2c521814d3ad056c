// A 350k-face scan imported into a live session (issue 14 item 4): the master makes it
// ready (master/net/library_import.h: re-tessellation to the session's 4 cm quality),
// applies the LOAD_MESH to its own Scene and sends it; 8 replicas on loopback (threads
// of this process, as bench/live_cluster.h runs them) parse and build it. Timed:
//   BM_PrepareScan            the master's re-tessellation of the scan (once per import)
//   BM_ImportToAllReplicas/0  the prepared mesh: master apply + send -> all 8 applied
//   BM_ImportToAllReplicas/1  the scan's own bytes, not re-tessellated (what a session at
//                             the scan's resolution would send): the same path
// The scan is a 0.3 m icosphere at 2.67 mm edges (348k faces) with deterministic radial
// noise and two colours, written as a PLY from elsewhere (no IMC comment).
#include <benchmark/benchmark.h>

#include <cmath>

#include "bench/live_cluster.h"
#include "master/net/library_import.h"
#include "mesh/import.h"
#include "mesh/io_ply.h"
#include "mesh/primitives.h"
#include "protocol/net/large_buffers.h"

namespace {

using namespace imc;
using imc::bench::Clock;
using imc::bench::now_ns;

const master::SavedMesh& scan() {
  static const master::SavedMesh file = [] {
    mesh::TessellationParams p;
    p.edge_length = 0.00267f;
    mesh::Mesh m = mesh::make_primitive(mesh::Shape::sphere, 0.3f, {0, 0, 0}, p).value();
    std::uint32_t h = 12345;
    for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
      const mesh::VertexId v(i);
      if (!m.is_live(v)) continue;
      h = h * 1664525u + 1013904223u;  // LCG: noise of +-0.5 mm along the radius
      const float noise = (static_cast<float>(h >> 8) / 16777216.0f - 0.5f) * 0.001f;
      const glm::vec3 q = m.position(v);
      m.set_position(v, q * (1.0f + noise / 0.3f));
      m.set_color(v, q.y > 0 ? glm::vec4(0.8f, 0.6f, 0.4f, 1) : glm::vec4(0.2f, 0.5f, 0.2f, 1));
    }
    std::string ply = mesh::write_ply(mesh::mesh_to_data(m));
    const std::string comment = "comment IMC mesh\n";
    ply.erase(ply.find(comment), comment.size());
    return master::SavedMesh{"scan.ply", protocol::MeshFormat::ply,
                             protocol::Bytes(ply.begin(), ply.end())};
  }();
  return file;
}

void BM_PrepareScan(benchmark::State& state) {
  std::uint32_t faces_out = 0;
  for (auto _ : state) {
    auto prepared = master::net::prepare_library_mesh(scan(), 0.04f);
    if (!prepared) state.SkipWithError(prepared.error().message().c_str());
    faces_out = prepared->faces_out;
    benchmark::DoNotOptimize(prepared);
  }
  state.counters["faces_in"] = 348480;
  state.counters["faces_out"] = faces_out;
  state.counters["bytes_in"] = static_cast<double>(scan().bytes.size());
}
BENCHMARK(BM_PrepareScan)->Iterations(3)->Unit(benchmark::kMillisecond);

void BM_ImportToAllReplicas(benchmark::State& state) {
  const bool raw = state.range(0) == 1;
  const master::SavedMesh file =
      raw ? scan() : master::net::prepare_library_mesh(scan(), 0.04f).value().mesh;
  bench::Cluster cluster(2000, 8);
  std::vector<double> master_ms, deliver_ms;
  for (auto _ : state) {
    const std::int64_t t0 = now_ns();
    const protocol::Command c = bench::stamp(
        cluster.scene,
        protocol::LoadMesh{.format = file.format, .name = file.name, .bytes = file.bytes});
    const std::int64_t applied = cluster.send_and_wait(c, 60000);
    if (applied < 0) {
      state.SkipWithError("not every replica applied the LOAD_MESH");
      break;
    }
    master_ms.push_back(static_cast<double>(cluster.sent_ns - t0) / 1e6);
    deliver_ms.push_back(static_cast<double>(applied - cluster.sent_ns) / 1e6);
    state.SetIterationTime(static_cast<double>(applied - t0) / 1e9);
  }
  state.counters["faces"] = cluster.scene.mesh().face_count();
  state.counters["bytes"] = static_cast<double>(file.bytes.size());
  state.counters["replicas"] = 8;
  state.counters["master_apply_ms"] = bench::percentile(master_ms, 0.5);
  state.counters["send_to_last_applied_ms"] = bench::percentile(deliver_ms, 0.5);
}
BENCHMARK(BM_ImportToAllReplicas)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  imc::protocol::net::keep_large_buffers();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
