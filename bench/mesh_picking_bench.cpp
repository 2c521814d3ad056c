// Picking at 1M vertices: nearest vertex and spotlight through the SpatialGrid versus
// brute force over every vertex (same queries, same run), plus the incremental grid
// update per moved vertex, and ray casting through the FaceGrid versus every face.
// Target (issue 3): <= 20 us per query, >= 100x brute force.
// Run: imc-bench-mesh_picking --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "base/det_math.h"
#include "mesh/picking.h"
#include "mesh/spatial_grid.h"

namespace {

using namespace imc::mesh;

constexpr std::uint32_t kVertices = 1'000'000;
constexpr double kRadius = 0.5;  // metres: a sphere the size of a large sculpture

// Fibonacci sphere: even spacing, about sqrt(4 pi r^2 / n) = 1.8 mm apart.
struct Scene {
  Mesh mesh;
  SpatialGrid grid{1.0f};
  float spacing = 0.0f;
  std::vector<glm::vec3> queries;      // within +-1 spacing of the surface (a cursor on it)
  std::vector<glm::vec3> far_queries;  // 2.5-5 spacings off the surface (no vertex close by)
  std::vector<glm::vec3> path;         // a wand sweeping over the surface, 1 mm per frame
  std::vector<Spotlight> spotlights;   // 5-20 cm off the surface, pointing at it

  Scene() {
    const double golden = imc::base::det::kPi * (3.0 - imc::base::det::sqrt(5.0));
    for (std::uint32_t i = 0; i < kVertices; ++i) {
      const double y = 1.0 - 2.0 * (i + 0.5) / kVertices;
      const double r = imc::base::det::sqrt(1.0 - y * y);
      const auto sc = imc::base::det::sincos(golden * i);
      mesh.add_vertex(glm::vec3(glm::dvec3(sc.cos * r, y, sc.sin * r) * kRadius));
    }
    spacing = static_cast<float>(
        imc::base::det::sqrt(4.0 * imc::base::det::kPi * kRadius * kRadius / kVertices));
    grid = SpatialGrid(SpatialGrid::cell_size_for(spacing));
    grid.rebuild(mesh);
    std::uint64_t s = 1;
    auto uniform = [&] {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(s >> 11) / 9007199254740992.0;
    };
    for (int q = 0; q < 1024; ++q) {
      const glm::dvec3 dir =
          glm::normalize(glm::dvec3(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5));
      queries.emplace_back(dir * (kRadius + (uniform() - 0.5) * 2.0 * spacing));
      far_queries.emplace_back(
          dir * (kRadius + (uniform() < 0.5 ? -1.0 : 1.0) * (2.5 + 2.5 * uniform()) * spacing));
      const auto sc = imc::base::det::sincos(q * 0.002);  // 1 mm steps along a great circle
      path.emplace_back(glm::dvec3(sc.cos, 0.3 * sc.sin, sc.sin) *
                        (kRadius / imc::base::det::sqrt(1.0 + 0.09 * sc.sin * sc.sin)));
      Spotlight sp;
      sp.origin = glm::vec3(dir * (kRadius + 0.05 + 0.15 * uniform()));
      sp.direction =
          glm::vec3(-dir + 0.2 * glm::dvec3(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5));
      sp.max_distance = 0.5f;
      spotlights.push_back(sp);
    }
  }
};

Scene& scene() {
  static Scene s;
  return s;
}

void BM_NearestGrid(benchmark::State& state) {
  Scene& sc = scene();
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nearest_vertex(sc.grid, sc.queries[q++ & 1023]));
  }
  state.counters["vertices"] = kVertices;
  state.counters["cells"] = static_cast<double>(sc.grid.cell_count());
}

void BM_NearestGridFar(benchmark::State& state) {
  Scene& sc = scene();
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nearest_vertex(sc.grid, sc.far_queries[q++ & 1023]));
  }
}

void BM_NearestGridPath(benchmark::State& state) {
  Scene& sc = scene();
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nearest_vertex(sc.grid, sc.path[q++ & 1023]));
  }
}

void BM_NearestBrute(benchmark::State& state) {
  Scene& sc = scene();
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nearest_vertex_brute(sc.mesh, sc.queries[q++ & 1023]));
  }
}

void BM_SpotlightGrid(benchmark::State& state) {
  Scene& sc = scene();
  std::size_t q = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    const VertexPick p = pick_spotlight(sc.grid, sc.spotlights[q++ & 1023]);
    found += p.vertex.is_valid() ? 1 : 0;
    benchmark::DoNotOptimize(p);
  }
  state.counters["found_share"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}

void BM_SpotlightBrute(benchmark::State& state) {
  Scene& sc = scene();
  std::size_t q = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pick_spotlight_brute(sc.mesh, sc.spotlights[q++ & 1023]));
  }
}

// One vertex moved by about an edge length, as a drag moves ~thousands per frame.
void BM_GridMove(benchmark::State& state) {
  Scene& sc = scene();
  std::uint32_t v = 0;
  float sign = 1.0f;
  for (auto _ : state) {
    const VertexId id(v);
    sc.grid.move(id, sc.mesh.position(id) * (1.0f + sign * sc.spacing));
    v = (v + 7919) % kVertices;
    if (v < 7919) sign = -sign;
  }
  sc.grid.rebuild(sc.mesh);
}

// Ray casting on a bumpy 600 x 600 vertex sheet (718,802 faces), rays from 30 cm above.
struct Sheet {
  Mesh mesh;
  FaceGrid grid{1.0f};
  std::vector<std::pair<glm::vec3, glm::vec3>> rays;
  Sheet() {
    constexpr std::uint32_t n = 600;
    constexpr float h = 0.002f;
    std::vector<glm::vec3> pos;
    std::vector<std::uint32_t> tris;
    for (std::uint32_t y = 0; y < n; ++y) {
      for (std::uint32_t x = 0; x < n; ++x) {
        const auto sc = imc::base::det::sincos(0.05 * x + 0.03 * y);
        pos.emplace_back(x * h, y * h, static_cast<float>(0.01 * sc.sin * sc.cos));
      }
    }
    for (std::uint32_t y = 0; y + 1 < n; ++y) {
      for (std::uint32_t x = 0; x + 1 < n; ++x) {
        const std::uint32_t a = y * n + x;
        tris.insert(tris.end(), {a, a + 1, a + n + 1, a, a + n + 1, a + n});
      }
    }
    mesh = std::move(Mesh::from_triangles(pos, tris).value());
    grid = FaceGrid(SpatialGrid::cell_size_for(h));
    grid.rebuild(mesh);
    std::uint64_t s = 5;
    auto uniform = [&] {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<float>(static_cast<double>(s >> 11) / 9007199254740992.0);
    };
    for (int q = 0; q < 1024; ++q) {
      const glm::vec3 o(uniform() * n * h, uniform() * n * h, 0.3f);
      rays.emplace_back(o, glm::vec3(uniform() - 0.5f, uniform() - 0.5f, -1.0f));
    }
  }
};

Sheet& sheet() {
  static Sheet s;
  return s;
}

void BM_RaycastGrid(benchmark::State& state) {
  Sheet& sh = sheet();
  std::size_t q = 0;
  for (auto _ : state) {
    const auto& r = sh.rays[q++ & 1023];
    benchmark::DoNotOptimize(sh.grid.raycast(sh.mesh, r.first, r.second));
  }
  state.counters["faces"] = sh.mesh.face_count();
}

void BM_RaycastBrute(benchmark::State& state) {
  Sheet& sh = sheet();
  std::size_t q = 0;
  for (auto _ : state) {
    const auto& r = sh.rays[q++ & 1023];
    benchmark::DoNotOptimize(raycast(sh.mesh, r.first, r.second));
  }
}

BENCHMARK(BM_NearestGrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NearestGridFar)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NearestGridPath)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NearestBrute)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SpotlightGrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SpotlightBrute)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GridMove)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RaycastGrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RaycastBrute)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
