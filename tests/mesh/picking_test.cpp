// Picking: the spotlight rule of thesis §3.5.7 (figure 3.14), grid search equal to
// brute force on random meshes, and ray-triangle intersection / surface points.
#include "mesh/picking.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "base/rng.h"
#include "mesh/import.h"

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

Mesh cloud(const std::vector<glm::vec3>& points) {
  Mesh m;
  for (const glm::vec3& p : points) m.add_vertex(p);
  return m;
}

// A bumpy sheet of n x n vertices with spacing h, jittered.
Mesh sheet(int n, float h, Rng& rng) {
  std::vector<glm::vec3> pos;
  std::vector<std::uint32_t> tris;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      pos.emplace_back(x * h + rng.uniform(-0.3f, 0.3f) * h, y * h + rng.uniform(-0.3f, 0.3f) * h,
                       rng.uniform(-1.0f, 1.0f) * h);
    }
  }
  const auto un = static_cast<std::uint32_t>(n);
  for (std::uint32_t y = 0; y + 1 < un; ++y) {
    for (std::uint32_t x = 0; x + 1 < un; ++x) {
      const std::uint32_t a = y * un + x;
      tris.insert(tris.end(), {a, a + 1, a + un + 1, a, a + un + 1, a + un});
    }
  }
  imc::base::Result<Mesh> m = Mesh::from_triangles(pos, tris);
  REQUIRE(m.ok());
  return std::move(m.value());
}

SpatialGrid grid_of(const Mesh& m, float cell) {
  SpatialGrid g(cell);
  g.rebuild(m);
  return g;
}

}  // namespace

TEST_CASE(
    "spotlight: thesis figure 3.14 - the nearer vertex beats the one on the ray until the wand "
    "comes closer") {
  // Wand at the origin pointing along -z. Vertex 0 ("vertex 1" in the figure) is near
  // but off the ray; vertex 1 ("vertex 3") lies on the ray, farther away.
  const Mesh m = cloud({{0.06f, 0.0f, -0.2f}, {0.0f, 0.0f, -0.5f}, {0.3f, 0.0f, -0.3f}});
  const SpatialGrid g = grid_of(m, 0.1f);
  Spotlight s;
  s.origin = glm::vec3(0.0f);
  s.direction = glm::vec3(0.0f, 0.0f, -1.0f);
  CHECK(pick_spotlight(g, s).vertex == VertexId(0));
  const SpotlightRating rate(s);
  CHECK(rate({0.06f, 0.0f, -0.2f}) == doctest::Approx(std::sqrt(0.06 * 0.06 + 0.04) + 0.06));
  CHECK(rate({0.0f, 0.0f, -0.5f}) == doctest::Approx(0.5));
  // Vertex 2 is outside the 15 degree cone (0.3 off the ray at 0.3 along it).
  CHECK(rate({0.3f, 0.0f, -0.3f}) == std::numeric_limits<double>::infinity());
  // Walking towards "vertex 3" along the ray makes it the pick.
  s.origin = glm::vec3(0.0f, 0.0f, -0.4f);
  CHECK(pick_spotlight(g, s).vertex == VertexId(1));
  // Weighting the ray distance more picks it from where we started.
  s.origin = glm::vec3(0.0f);
  s.ray_weight = 5.0f;
  CHECK(pick_spotlight(g, s).vertex == VertexId(1));
}

TEST_CASE("spotlight: behind the wand only the near radius counts; max distance limits the reach") {
  const Mesh m = cloud({{0.0f, 0.0f, 0.3f}, {0.0f, 0.0f, 0.04f}, {0.0f, 0.0f, -2.0f}});
  const SpatialGrid g = grid_of(m, 0.05f);
  Spotlight s;
  s.near_radius = 0.05f;
  s.max_distance = 1.0f;
  CHECK(pick_spotlight(g, s).vertex == VertexId(1));  // 4 cm behind: within the near radius
  s.near_radius = 0.03f;
  CHECK_FALSE(pick_spotlight(g, s).vertex.is_valid());  // vertex 2 on the ray is 2 m away
  s.max_distance = 3.0f;
  CHECK(pick_spotlight(g, s).vertex == VertexId(2));
  s.direction = glm::vec3(0.0f);  // no ray: only the near sphere
  CHECK_FALSE(pick_spotlight(g, s).vertex.is_valid());
}

TEST_CASE("spotlight and nearest: grid search equals brute force on random meshes") {
  Rng rng{2024};
  int picked = 0;
  int queries = 0;
  for (const int n : {8, 40}) {
    const float h = 0.03f;
    const Mesh m = sheet(n, h, rng);
    for (const float cell : {SpatialGrid::cell_size_for(h), 0.5f * h, 7.0f * h}) {
      const SpatialGrid g = grid_of(m, cell);
      const glm::vec3 centre(0.5f * n * h, 0.5f * n * h, 0.0f);
      for (int q = 0; q < 300; ++q) {
        Spotlight s;
        s.origin = centre + rng.point(0.7f * n * h);
        s.direction = centre + rng.point(0.3f * n * h) - s.origin;
        s.cone_half_angle_deg = rng.uniform(1.0f, 40.0f);
        s.near_radius = rng.uniform(0.0f, 3.0f * h);
        s.ray_weight = q % 5 == 0 ? 0.0f : rng.uniform(0.0f, 4.0f);
        s.max_distance = q % 3 == 0 ? 0.2f : 10.0f;
        const VertexPick a = pick_spotlight(g, s);
        const VertexPick b = pick_spotlight_brute(m, s);
        REQUIRE(a.vertex == b.vertex);
        REQUIRE(a.rating == b.rating);
        picked += a.vertex.is_valid() ? 1 : 0;
        ++queries;
        const VertexPick c = nearest_vertex(g, s.origin);
        const VertexPick d = nearest_vertex_brute(m, s.origin);
        REQUIRE(c.vertex == d.vertex);
        REQUIRE(c.rating == d.rating);
      }
    }
  }
  CHECK(picked > queries / 4);  // the comparison is not dominated by empty results
  CHECK(picked < queries);
}

TEST_CASE(
    "spotlight: box_bound is a lower bound of the rating over the box, and tight for small boxes") {
  Rng rng{5};
  double worst_gap = 1e300;  // smallest (rating - bound) seen over qualifying points
  for (int q = 0; q < 3000; ++q) {
    Spotlight s;
    s.origin = rng.point(1.0f);
    s.direction = rng.point(1.0f);
    s.cone_half_angle_deg = rng.uniform(0.0f, 45.0f);
    s.near_radius = rng.uniform(0.0f, 0.2f);
    s.ray_weight = q % 5 == 0 ? 0.0f : rng.uniform(0.0f, 3.0f);
    s.max_distance = rng.uniform(0.2f, 3.0f);
    const SpotlightRating rate(s);
    const float size = q % 3 == 0 ? 0.01f : q % 3 == 1 ? 0.1f : 0.6f;
    // Boxes near the ray are the interesting ones: centre at a random point on it.
    const glm::vec3 dir =
        glm::length(s.direction) > 0.0f ? glm::normalize(s.direction) : glm::vec3(0, 0, 1);
    const glm::vec3 centre = s.origin + dir * rng.uniform(-0.3f, 2.0f) + rng.point(0.2f);
    const glm::dvec3 lo(centre - 0.5f * size), hi(centre + 0.5f * size);
    const double bound = rate.box_bound(lo, hi);
    for (int k = 0; k < 200; ++k) {
      glm::vec3 p(rng.uniform(0.0f, 1.0f), rng.uniform(0.0f, 1.0f), rng.uniform(0.0f, 1.0f));
      if (k < 8) p = glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);  // the corners too
      glm::vec3 x = glm::vec3(lo) + p * size;
      x = glm::clamp(x, glm::vec3(lo), glm::vec3(hi));  // lo, hi are floats: x stays in the box
      const double r = rate(x);
      if (r == std::numeric_limits<double>::infinity()) continue;
      REQUIRE_MESSAGE(r >= bound,
                      "query " << q << " point " << k << " rating " << r << " bound " << bound);
      worst_gap = std::min(worst_gap, r - bound);
    }
  }
  // Somewhere the bound comes within 1e-4 of a sampled rating (it is not just loose).
  CHECK(worst_gap < 1e-4);
}

TEST_CASE(
    "spotlight: grid search equals the brute-force argmin on a sphere cloud, ties to the lower "
    "id") {
  // Points on a sphere, each position used twice (the copies far apart in id order),
  // so exact ties are common; wands outside and inside pointing roughly at it, as
  // with a cursor near a sculpture (bench/mesh_picking_bench.cpp).
  Rng rng{77};
  std::vector<glm::vec3> pts;
  for (int i = 0; i < 3000; ++i) {
    glm::vec3 p = rng.point(1.0f);
    const float l = glm::length(p);
    if (!(l > 0.1f)) continue;
    pts.push_back(p * (0.5f / l));
  }
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) pts.push_back(pts[n - 1 - i]);
  const Mesh m = cloud(pts);
  int picked = 0;
  for (const float cell : {0.02f, 0.06f, 0.3f}) {
    const SpatialGrid g = grid_of(m, cell);
    for (int q = 0; q < 400; ++q) {
      const glm::vec3 dir = glm::normalize(rng.point(1.0f) + glm::vec3(0.0f, 0.0f, 1e-3f));
      Spotlight s;
      s.origin = dir * rng.uniform(0.2f, 0.8f);
      s.direction = -dir + rng.point(0.3f);
      s.cone_half_angle_deg = rng.uniform(0.0f, 30.0f);
      s.near_radius = rng.uniform(0.0f, 0.05f);
      s.ray_weight = q % 7 == 0 ? 0.0f : rng.uniform(0.0f, 3.0f);
      s.max_distance = rng.uniform(0.1f, 1.5f);
      if (q % 4 == 0) s.origin = pts[rng.next() % pts.size()];  // on a vertex (and its twin): a tie
      const VertexPick a = pick_spotlight(g, s);
      const VertexPick b = pick_spotlight_brute(m, s);
      REQUIRE(a.vertex == b.vertex);
      REQUIRE(a.rating == b.rating);
      if (a.vertex.is_valid()) {
        ++picked;
        // The winner's twin (id 2n - 1 - id) has the same rating; the lower id wins.
        CHECK(a.vertex.idx < 2 * n - 1 - a.vertex.idx);
      }
    }
  }
  CHECK(picked > 300);
}

TEST_CASE("ray-triangle: hit, barycentrics, both sides, misses") {
  const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  double t = 0, u = 0, v = 0;
  REQUIRE(intersect_triangle({0.25, 0.5, 2.0}, {0, 0, -1}, a, b, c, t, u, v));
  CHECK(t == 2.0);
  CHECK(u == 0.25);
  CHECK(v == 0.5);
  REQUIRE(intersect_triangle({0.25, 0.5, -2.0}, {0, 0, 2}, a, b, c, t, u, v));  // from behind
  CHECK(t == 1.0);
  CHECK_FALSE(
      intersect_triangle({0.75, 0.5, 2.0}, {0, 0, -1}, a, b, c, t, u, v));         // outside u+v<=1
  CHECK_FALSE(intersect_triangle({0.25, 0.5, 2.0}, {0, 0, 1}, a, b, c, t, u, v));  // pointing away
  CHECK_FALSE(intersect_triangle({0.25, 0.5, 2.0}, {1, 0, 0}, a, b, c, t, u, v));  // parallel
  CHECK_FALSE(intersect_triangle({0, 0, 1}, {0, 0, -1}, a, a, c, t, u, v));        // degenerate
}

TEST_CASE("raycast: the first face along the ray and the interpolated surface point and colour") {
  ImportOptions o;
  o.target_radius = 0.0f;
  imc::base::Result<Imported> cube =
      import_mesh_file(IMC_SOURCE_DIR "/tests/mesh/data/cube.obj", o);
  REQUIRE(cube.ok());
  Mesh& m = cube->mesh;
  const RayHit hit = raycast(m, {0.2f, 0.3f, 5.0f}, {0.0f, 0.0f, -1.0f});
  REQUIRE(hit.face.is_valid());
  CHECK(hit.t == doctest::Approx(4.0));
  CHECK(hit.position.x == doctest::Approx(0.2f));
  CHECK(hit.position.y == doctest::Approx(0.3f));
  CHECK(hit.position.z == 1.0f);
  CHECK_FALSE(raycast(m, {0.2f, 0.3f, 5.0f}, {0.0f, 0.0f, -1.0f}, 3.9).face.is_valid());
  CHECK_FALSE(raycast(m, {3.0f, 0.3f, 5.0f}, {0.0f, 0.0f, -1.0f}).face.is_valid());
  // From inside, the ray meets the far side.
  const RayHit inside = raycast(m, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f});
  CHECK(inside.t == doctest::Approx(1.0));
  CHECK(inside.position.x == 1.0f);
  // Colour interpolation at the barycentric of the hit.
  const auto corners = m.face_vertices(hit.face);
  m.set_color(corners[0], {1, 0, 0, 1});
  m.set_color(corners[1], {0, 1, 0, 1});
  m.set_color(corners[2], {0, 0, 1, 1});
  const glm::vec4 col = surface_color(m, hit.face, hit.u, hit.v);
  CHECK(col.r == doctest::Approx(1.0 - hit.u - hit.v));
  CHECK(col.g == doctest::Approx(hit.u));
  CHECK(col.b == doctest::Approx(hit.v));
  CHECK(col.a == doctest::Approx(1.0));
}

TEST_CASE("FaceGrid: raycast equals brute force on random bumpy sheets, also after edits") {
  Rng rng{99};
  for (const float cell_factor : {0.7f, 2.0f, 6.0f}) {
    CAPTURE(cell_factor);
    const float h = 0.03f;
    Mesh m = sheet(24, h, rng);
    // One huge face far off the sheet: lands in the "large" list.
    const VertexId a = m.add_vertex({-5.0f, -5.0f, 2.0f});
    const VertexId b = m.add_vertex({5.0f, -5.0f, 2.0f});
    const VertexId c = m.add_vertex({0.0f, 5.0f, 2.0f});
    REQUIRE(m.add_face(a, b, c).ok());
    FaceGrid g(cell_factor * h);
    ChangeCursor cursor;
    g.update(m, cursor);
    CHECK(g.size() == m.face_count());
    int hits = 0;
    for (int round = 0; round < 4; ++round) {
      for (int q = 0; q < 250; ++q) {
        const glm::vec3 centre(12 * h, 12 * h, 0.0f);
        const glm::vec3 o = centre + rng.point(0.6f);
        glm::vec3 d = centre + rng.point(0.3f) - o;
        if (q % 7 == 0) d = glm::vec3(0.0f, 0.0f, q % 2 ? 1.0f : -1.0f);  // axis-aligned
        if (q % 11 == 0) d.x = 0.0f;
        const double max_t = q % 5 == 0 ? 0.5 : std::numeric_limits<double>::infinity();
        const RayHit x = g.raycast(m, o, d, max_t);
        const RayHit y = raycast(m, o, d, max_t);
        REQUIRE(x.face == y.face);
        REQUIRE(x.t == y.t);
        REQUIRE(x.position == y.position);
        hits += x.face.is_valid() ? 1 : 0;
      }
      // Move some vertices (faces follow through the journal).
      for (int k = 0; k < 40; ++k) {
        const VertexId v(rng.next() % (24 * 24));
        m.set_position(v, m.position(v) + rng.point(0.04f));
      }
      g.update(m, cursor);
    }
    CHECK(hits > 200);
  }
}
