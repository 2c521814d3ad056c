// IMC remesh vs CGAL isotropic_remeshing, same input (level-6 icosphere, 81,920 faces),
// same target length and 3 iterations, in one run; plus a ~2,000-face patch clean-up
// after a drag-like displacement (IMC tessellate vs CGAL on the patch faces).
// Optional benchmark: built only when CGAL is found. Run with --benchmark_format=json.
#include <benchmark/benchmark.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <vector>

#include "mesh/remesh.h"
#include "tests/mesh/core_fixtures.h"

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

namespace {

SurfaceMesh to_cgal(const std::vector<glm::vec3>& p, const std::vector<std::uint32_t>& idx) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vs;
  vs.reserve(p.size());
  for (const auto& q : p) vs.push_back(sm.add_vertex(Point(q.x, q.y, q.z)));
  for (std::size_t f = 0; f < idx.size(); f += 3)
    sm.add_face(vs[idx[f]], vs[idx[f + 1]], vs[idx[f + 2]]);
  return sm;
}

double cgal_share_in_band(const SurfaceMesh& sm, double l) {
  std::size_t in = 0, all = 0;
  for (auto e : sm.edges()) {
    const double len = std::sqrt(CGAL::squared_distance(sm.point(sm.source(sm.halfedge(e))),
                                                        sm.point(sm.target(sm.halfedge(e)))));
    ++all;
    in += (len >= 0.8 * l && len <= 4.0 / 3.0 * l) ? 1 : 0;
  }
  return static_cast<double>(in) / static_cast<double>(all);
}

constexpr float kTarget = 0.0125f;  // ~190k faces on the unit sphere

void BM_ImcRemeshIcosphere6(benchmark::State& state) {
  const imc::mesh::Mesh base = imc::mesh::fixtures::icosphere(6);
  imc::mesh::Mesh m;
  for (auto _ : state) {
    state.PauseTiming();
    m = base;
    state.ResumeTiming();
    (void)imc::mesh::remesh(m, kTarget, 3);
  }
  state.counters["faces"] = m.face_count();
  state.counters["share_in_band"] = imc::mesh::edge_length_share(m, 0.8f, 4.0f / 3.0f);
}
BENCHMARK(BM_ImcRemeshIcosphere6)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_CgalRemeshIcosphere6(benchmark::State& state) {
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  imc::mesh::fixtures::icosphere_arrays(6, p, idx);
  SurfaceMesh sm;
  for (auto _ : state) {
    state.PauseTiming();
    sm = to_cgal(p, idx);
    state.ResumeTiming();
    PMP::isotropic_remeshing(faces(sm), kTarget, sm, CGAL::parameters::number_of_iterations(3));
  }
  state.counters["faces"] = static_cast<double>(sm.number_of_faces());
  state.counters["share_in_band"] = cgal_share_in_band(sm, kTarget);
}
BENCHMARK(BM_CgalRemeshIcosphere6)->Unit(benchmark::kMillisecond)->Iterations(2);

// Patch clean-up: the faces within the radius holding ~2,000 faces around vertex 0
// after pushing their vertices out by 1.5 L with a smooth falloff, remeshed at the
// mesh's own edge length (CGAL: 1 iteration on that face range; IMC: tessellate).
struct Patch {
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  std::vector<std::uint32_t> moved;  // vertex indices
  float l = 0;
};

Patch make_patch(std::uint32_t level) {
  Patch pt;
  imc::mesh::fixtures::icosphere_arrays(level, pt.p, pt.idx);
  double sum = 0;
  for (std::size_t f = 0; f < pt.idx.size(); f += 3)
    sum += glm::length(pt.p[pt.idx[f]] - pt.p[pt.idx[f + 1]]);
  pt.l = static_cast<float>(sum / static_cast<double>(pt.idx.size() / 3));
  const float r = std::sqrt(4.0f * 2000.0f / static_cast<float>(pt.idx.size() / 3));
  const glm::vec3 c = pt.p[0];
  for (std::uint32_t i = 0; i < pt.p.size(); ++i) {
    const glm::vec3 d = pt.p[i] - c;
    const float w = 1.0f - glm::dot(d, d) / (r * r);
    if (w <= 0.0f) continue;
    pt.p[i] += glm::normalize(c) * (1.5f * pt.l * w * w);
    pt.moved.push_back(i);
  }
  return pt;
}

void BM_ImcPatch(benchmark::State& state) {
  const Patch pt = make_patch(static_cast<std::uint32_t>(state.range(0)));
  imc::mesh::TessellationParams tp;
  tp.edge_length = pt.l;
  const imc::mesh::Mesh base = std::move(imc::mesh::Mesh::from_triangles(pt.p, pt.idx, tp).value());
  std::vector<imc::mesh::VertexId> seeds;
  for (std::uint32_t i : pt.moved) seeds.push_back(imc::mesh::VertexId(i));
  imc::mesh::Mesh m;
  for (auto _ : state) {
    state.PauseTiming();
    m = base;
    state.ResumeTiming();
    (void)imc::mesh::tessellate(m, seeds);
  }
  state.counters["faces"] = m.face_count();
  state.counters["moved_vertices"] = static_cast<double>(seeds.size());
}
BENCHMARK(BM_ImcPatch)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_CgalPatch(benchmark::State& state) {
  const Patch pt = make_patch(static_cast<std::uint32_t>(state.range(0)));
  SurfaceMesh sm;
  std::size_t patch_faces = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sm = to_cgal(pt.p, pt.idx);
    std::vector<bool> moved(pt.p.size(), false);
    for (std::uint32_t i : pt.moved) moved[i] = true;
    std::vector<SurfaceMesh::Face_index> patch;
    for (auto f : sm.faces()) {
      bool any = false;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) any = any || moved[v.idx()];
      if (any) patch.push_back(f);
    }
    patch_faces = patch.size();
    state.ResumeTiming();
    PMP::isotropic_remeshing(patch, pt.l, sm, CGAL::parameters::number_of_iterations(1));
  }
  state.counters["faces"] = static_cast<double>(sm.number_of_faces());
  state.counters["patch_faces"] = static_cast<double>(patch_faces);
}
BENCHMARK(BM_CgalPatch)->Arg(5)->Arg(7)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
