// SpatialGrid: incremental insert/move/remove and journal updates keep the nearest-
// vertex query identical to brute force (same id, same rating) over seeded random runs.
#include "mesh/spatial_grid.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "base/rng.h"
#include "mesh/picking.h"

using namespace imc::mesh;

namespace {

// Points and floats from the project's seeded generator (base/rng.h).
struct Rng {
  imc::base::Rng r;
  explicit Rng(std::uint64_t seed) : r(seed) {}
  std::uint32_t next() { return r.next32(); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * r.unit(); }
  glm::vec3 point(float radius) {
    const float x = uniform(-radius, radius);
    const float y = uniform(-radius, radius);
    return {x, y, uniform(-radius, radius)};
  }
};

// Reference: positions by id, absent ones flagged.
struct Reference {
  std::vector<glm::vec3> p;
  std::vector<bool> live;
  VertexPick nearest(glm::vec3 q, double max = std::numeric_limits<double>::infinity()) const {
    VertexPick best;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (!live[i]) continue;
      const glm::dvec3 d = glm::dvec3(p[i]) - glm::dvec3(q);
      const double dist = std::sqrt(glm::dot(d, d));
      if (dist <= max && dist < best.rating) best = {VertexId(i), dist};
    }
    return best;
  }
};

}  // namespace

TEST_CASE("SpatialGrid: insert, move, remove keep counts and membership") {
  SpatialGrid g(0.1f);
  CHECK(g.size() == 0);
  CHECK_FALSE(nearest_vertex(g, glm::vec3(0)).vertex.is_valid());
  g.insert(VertexId(3), {0.05f, 0.05f, 0.05f});
  g.insert(VertexId(7), {1.0f, 0.0f, 0.0f});
  CHECK(g.size() == 2);
  CHECK(g.contains(VertexId(3)));
  CHECK_FALSE(g.contains(VertexId(4)));
  CHECK(nearest_vertex(g, glm::vec3(0.9f, 0, 0)).vertex == VertexId(7));
  g.move(VertexId(3), {0.95f, 0.0f, 0.0f});  // to another cell
  CHECK(g.size() == 2);
  CHECK(nearest_vertex(g, glm::vec3(0.9f, 0, 0)).vertex == VertexId(3));
  g.move(VertexId(3), {0.96f, 0.0f, 0.0f});  // inside the same cell
  CHECK(nearest_vertex(g, glm::vec3(0.9f, 0, 0)).rating == doctest::Approx(0.06));
  g.remove(VertexId(3));
  g.remove(VertexId(3));  // absent: no-op
  CHECK(g.size() == 1);
  CHECK(nearest_vertex(g, glm::vec3(0.9f, 0, 0)).vertex == VertexId(7));
  CHECK_FALSE(nearest_vertex(g, glm::vec3(0.9f, 0, 0), 0.05f).vertex.is_valid());
  g.clear();
  CHECK(g.size() == 0);
}

TEST_CASE("SpatialGrid: equal distances go to the lower vertex id") {
  SpatialGrid g(0.05f);
  g.insert(VertexId(9), {0.1f, 0.0f, 0.0f});
  g.insert(VertexId(2), {-0.1f, 0.0f, 0.0f});
  g.insert(VertexId(5), {0.0f, 0.1f, 0.0f});
  CHECK(nearest_vertex(g, glm::vec3(0)).vertex == VertexId(2));
  g.insert(VertexId(1), {0.1f, 0.0f, 0.0f});
  CHECK(nearest_vertex(g, glm::vec3(0)).vertex == VertexId(1));
}

TEST_CASE("SpatialGrid: extreme and non-finite positions are clamped, never crash") {
  SpatialGrid g(0.01f);
  const float inf = std::numeric_limits<float>::infinity();
  g.insert(VertexId(0), {1e30f, -1e30f, 0.0f});
  g.insert(VertexId(1), {inf, 0.0f, 0.0f});
  g.insert(VertexId(2), {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f});
  g.insert(VertexId(3), {0.5f, 0.5f, 0.5f});
  CHECK(g.size() == 4);
  CHECK(nearest_vertex(g, glm::vec3(0)).vertex == VertexId(3));
  CHECK(nearest_vertex(g, glm::vec3(1e30f, -1e30f, 0.0f)).vertex == VertexId(0));
}

TEST_CASE("SpatialGrid: seeded random insert/move/remove runs match brute force") {
  for (const float cell : {0.02f, 0.1f, 0.5f}) {
    CAPTURE(cell);
    Rng rng{42};
    SpatialGrid g(cell);
    Reference ref;
    ref.p.assign(600, glm::vec3(0));
    ref.live.assign(600, false);
    for (int op = 0; op < 6000; ++op) {
      const std::uint32_t id = rng.next() % 600;
      const std::uint32_t kind = rng.next() % 10;
      if (kind < 6) {
        const glm::vec3 p =
            ref.live[id] && kind < 3 ? ref.p[id] + rng.point(0.05f) : rng.point(1.0f);
        g.insert(VertexId(id), p);
        ref.p[id] = p;
        ref.live[id] = true;
      } else {
        g.remove(VertexId(id));
        ref.live[id] = false;
      }
      if (op % 60 == 0) {
        for (int q = 0; q < 20; ++q) {
          const glm::vec3 at = rng.point(1.3f);
          const float max = q % 4 == 0 ? 0.1f : std::numeric_limits<float>::infinity();
          const VertexPick a = nearest_vertex(g, at, max);
          const VertexPick b = ref.nearest(at, max);
          REQUIRE(a.vertex == b.vertex);
          REQUIRE(a.rating == b.rating);
        }
      }
    }
    std::size_t live = 0;
    for (const bool l : ref.live) live += l ? 1 : 0;
    CHECK(g.size() == live);
  }
}

TEST_CASE("SpatialGrid: journal updates follow a mesh whose vertices move and appear") {
  // A 20 x 20 vertex sheet.
  std::vector<glm::vec3> pos;
  std::vector<std::uint32_t> tris;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) pos.emplace_back(x * 0.05f, y * 0.05f, 0.0f);
  }
  for (std::uint32_t y = 0; y + 1 < 20; ++y) {
    for (std::uint32_t x = 0; x + 1 < 20; ++x) {
      const std::uint32_t a = y * 20 + x;
      tris.insert(tris.end(), {a, a + 1, a + 21, a, a + 21, a + 20});
    }
  }
  imc::base::Result<Mesh> built = Mesh::from_triangles(pos, tris);
  REQUIRE(built.ok());
  Mesh& mesh = built.value();
  SpatialGrid g(SpatialGrid::cell_size_for(0.05f));
  ChangeCursor cursor;
  g.update(mesh, cursor);  // first call: everything
  CHECK(g.size() == 400);
  Rng rng{7};
  for (int round = 0; round < 20; ++round) {
    for (int k = 0; k < 15; ++k) {
      const VertexId v(rng.next() % mesh.vertex_slots());
      mesh.set_position(v, mesh.position(v) + rng.point(0.08f));
    }
    if (round % 5 == 0) mesh.add_vertex(rng.point(0.5f));
    g.update(mesh, cursor);
    CHECK(g.size() == mesh.vertex_count());
    for (int q = 0; q < 30; ++q) {
      const glm::vec3 at = rng.point(0.6f) + glm::vec3(0.5f, 0.5f, 0.0f);
      const VertexPick a = nearest_vertex(g, at);
      const VertexPick b = nearest_vertex_brute(mesh, at);
      REQUIRE(a.vertex == b.vertex);
      REQUIRE(a.rating == b.rating);
    }
  }
}
