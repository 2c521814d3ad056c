// Google Benchmark programs for mesh import (issue 17: "import a 191k-face binary PLY
// <= 150 ms, a 1M-face scan <= 1 s"): a geodesic sphere of about 200k and 1.3M faces is
// written as binary PLY once, then each phase of `imc-mesh info` is timed on it:
//   BM_ParsePly    bytes -> MeshData (mesh/io_ply)
//   BM_BuildMesh   MeshData -> Mesh: merge, manifold filter, fans, scale, half-edges,
//                  sharp edges (mesh/import build_mesh)
//   BM_Describe    the summary `info` prints: counts, border loops, validate, hash
//   BM_InfoFile    the whole `imc-mesh info FILE` work: read + parse + build + describe
// Run: imc-bench-mesh_io --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

#include <unistd.h>

#include "mesh/commands/commands.h"
#include "mesh/commands/report.h"
#include "mesh/commands/summary.h"
#include "mesh/import.h"
#include "mesh/io_ply.h"
#include "mesh/primitives.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

// About 200k faces: the 0.3 m sphere primitive at L = 3.5 mm (204,020 faces). About 1M:
// a level-8 icosphere (1,310,720 faces; the primitive's size bound stops below that).
Mesh make_sample(std::int64_t faces) {
  if (faces >= 1'000'000) return fixtures::icosphere(8, 0.3f);
  TessellationParams params;
  params.edge_length = 0.0035f;
  auto mesh = make_primitive(Shape::sphere, 0.3f, glm::vec3(0.0f), params);
  if (!mesh) std::abort();
  return std::move(*mesh);
}

struct Sample {
  std::string bytes;  // binary PLY
  std::string path;   // the same bytes on disk
  MeshData data;
  std::size_t faces = 0;
};

const Sample& sample(std::int64_t faces) {
  static std::map<std::int64_t, Sample> cache;
  auto it = cache.find(faces);
  if (it != cache.end()) return it->second;
  const Mesh mesh = make_sample(faces);
  Sample s;
  s.data = mesh_to_data(mesh);
  s.faces = mesh.face_count();
  PlyWriteOptions o;
  o.encoding = PlyEncoding::binary_little_endian;
  s.bytes = write_ply(s.data, o);
  s.path =
      "/tmp/imc-bench-mesh_io-" + std::to_string(getpid()) + "-" + std::to_string(faces) + ".ply";
  if (!write_mesh_data(s.data, s.path, FileFormat::ply_binary)) std::abort();
  auto parsed = parse_ply(s.bytes, "bench.ply");
  if (!parsed) std::abort();
  s.data = std::move(*parsed);
  return cache.emplace(faces, std::move(s)).first->second;
}

void BM_ParsePly(benchmark::State& state) {
  const Sample& s = sample(state.range(0));
  for (auto _ : state) {
    auto d = parse_ply(s.bytes, "bench.ply");
    benchmark::DoNotOptimize(d);
  }
  state.counters["faces"] = static_cast<double>(s.faces);
  state.counters["file_bytes"] = static_cast<double>(s.bytes.size());
}

void BM_BuildMesh(benchmark::State& state) {
  const Sample& s = sample(state.range(0));
  ImportOptions options;
  for (auto _ : state) {
    auto m = build_mesh(s.data, "bench.ply", options);
    if (!m) state.SkipWithError("build_mesh failed");
    benchmark::DoNotOptimize(m);
  }
  state.counters["faces"] = static_cast<double>(s.faces);
}

void BM_Describe(benchmark::State& state) {
  const Sample& s = sample(state.range(0));
  auto m = build_mesh(s.data, "bench.ply", ImportOptions{});
  if (!m) std::abort();
  for (auto _ : state) {
    commands::Report r;
    benchmark::DoNotOptimize(commands::describe(m->mesh, r));
  }
  state.counters["faces"] = static_cast<double>(s.faces);
}

void BM_InfoFile(benchmark::State& state) {
  const Sample& s = sample(state.range(0));
  commands::FileOptions in;
  in.path = s.path;
  for (auto _ : state) {
    auto out = commands::info(in);
    if (!out) state.SkipWithError("info failed");
    benchmark::DoNotOptimize(out);
  }
  state.counters["faces"] = static_cast<double>(s.faces);
}

BENCHMARK(BM_ParsePly)->Arg(200'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildMesh)->Arg(200'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Describe)->Arg(200'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InfoFile)->Arg(200'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (std::int64_t faces : {200'000, 1'000'000}) std::remove(sample(faces).path.c_str());
  return 0;
}
