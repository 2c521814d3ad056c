// Dynamic tessellation (mesh/remesh.h): local clean-up after edits, global remesh,
// determinism, caps, border and sharp preservation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "base/rng.h"
#include "mesh/operations.h"
#include "mesh/primitives.h"
#include "mesh/remesh.h"
#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/surface_projector.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

// A drag-like edit: every vertex within `radius` of `centre` moves by `offset` times
// a smooth polynomial falloff (1 - d^2/r^2)^2. Returns the moved vertices, id order.
std::vector<VertexId> displace(Mesh& m, glm::vec3 centre, float radius, glm::vec3 offset) {
  std::vector<VertexId> moved;
  const float r2 = radius * radius;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    const glm::vec3 d = m.position(v) - centre;
    const float d2 = glm::dot(d, d);
    if (d2 >= r2) continue;
    const float w = 1.0f - d2 / r2;
    m.set_position(v, m.position(v) + offset * (w * w));
    moved.push_back(v);
  }
  return moved;
}

Mesh sphere_with_l(std::uint32_t level, float l) {
  Mesh m = fixtures::icosphere(level);
  TessellationParams p = m.params();
  p.edge_length = l;
  m.set_params(p);
  return m;
}

}  // namespace

TEST_CASE("tessellate: a mesh already in band is left alone") {
  Mesh g = fixtures::grid(6);
  TessellationParams p = g.params();
  p.edge_length = 1.1f;  // edges 1 and sqrt 2 both inside [0.88, 1.467]
  g.set_params(p);
  const auto before = serialize(g);
  std::vector<VertexId> all;
  for (std::uint32_t i = 0; i < g.vertex_slots(); ++i) all.push_back(VertexId(i));
  const TessellationStats s = tessellate(g, all);
  CHECK(s.splits == 0);
  CHECK(s.collapses == 0);
  CHECK(s.passes == 1);
  CHECK_FALSE(s.capped);
  CHECK(serialize(g) == before);
}

TEST_CASE("tessellate: a stretched region is split back into band, rest untouched") {
  Mesh m = sphere_with_l(4, 0.08f);  // level-4 edges are about 0.075
  REQUIRE(edge_length_share(m, 0.8f, 4.0f / 3.0f) > 0.95);
  const auto moved = displace(m, {0, 0, 1}, 0.4f, {0, 0, 0.5f});
  REQUIRE(moved.size() > 20);
  const auto far_before = m.position(VertexId(3));  // (1,-t,0) side: far from the edit
  const TessellationStats s = tessellate(m, moved);
  CHECK(s.splits > 10);
  CHECK_FALSE(s.capped);
  CHECK(validate(m).ok());
  CHECK(m.position(VertexId(3)) == far_before);
  CHECK(edge_length_share(m, 0.8f, 4.0f / 3.0f) > 0.9);
  CHECK(state_hash(m) == full_state_hash(m));
}

TEST_CASE("tessellate: events describe every split and collapse in order") {
  Mesh m = sphere_with_l(3, 0.15f);
  const auto moved = displace(m, {0, 1, 0}, 0.6f, {0.1f, 0.6f, 0});
  std::vector<TessellationEvent> events;
  const TessellationStats s = tessellate(m, moved, &events);
  std::uint32_t splits = 0, collapses = 0;
  for (const TessellationEvent& e : events) {
    if (e.kind == TessellationEvent::Kind::split) {
      ++splits;
      CHECK(e.a.is_valid());
      CHECK(e.b.is_valid());
    } else {
      ++collapses;
      CHECK_FALSE(e.b.is_valid());
    }
  }
  CHECK(splits == s.splits);
  CHECK(collapses == s.collapses);
  REQUIRE(s.splits > 0);
  // Without the event list the result is the same.
  Mesh n = sphere_with_l(3, 0.15f);
  (void)tessellate(n, displace(n, {0, 1, 0}, 0.6f, {0.1f, 0.6f, 0}));
  CHECK(serialize(n) == serialize(m));
}

TEST_CASE("tessellate: result independent of seed order and duplicates; bit-identical runs") {
  auto run = [](bool shuffle) {
    Mesh m = sphere_with_l(3, 0.15f);
    auto moved = displace(m, {0, 1, 0}, 0.6f, {0.1f, 0.4f, 0});
    if (shuffle) {
      std::reverse(moved.begin(), moved.end());
      moved.insert(moved.end(), moved.begin(), moved.begin() + 5);
    }
    const auto s = tessellate(m, moved);
    return std::make_pair(s, serialize(m));
  };
  const auto a = run(false);
  const auto b = run(true);
  CHECK(a.first == b.first);
  CHECK(a.second == b.second);
  CHECK(run(false).second == a.second);
}

TEST_CASE("tessellate: hard operation cap stops cleanly") {
  Mesh m = sphere_with_l(3, 0.05f);  // far too coarse for L: everything wants splitting
  TessellationParams p = m.params();
  p.max_operations = 5;
  m.set_params(p);
  std::vector<VertexId> all;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) all.push_back(VertexId(i));
  const TessellationStats s = tessellate(m, all);
  CHECK(s.capped);
  CHECK(s.splits + s.collapses + s.flips == 5);
  CHECK(validate(m).ok());
}

TEST_CASE("tessellate: many drag edits keep invariants and the incremental hash exact") {
  Mesh m = sphere_with_l(4, 0.075f);
  imc::base::Rng rng(5);
  for (int i = 0; i < 60; ++i) {
    const glm::vec3 c =
        glm::normalize(glm::vec3(rng.unit() - 0.5f, rng.unit() - 0.5f, rng.unit() - 0.5f));
    const glm::vec3 off = (glm::vec3(rng.unit(), rng.unit(), rng.unit()) - 0.5f) * 0.2f;
    const auto moved = displace(m, c, 0.3f, off);
    (void)tessellate(m, moved);
    if (i % 10 == 9) {
      const auto r = validate(m);
      REQUIRE_MESSAGE(r.ok(), r.text());
      REQUIRE(state_hash(m) == full_state_hash(m));
    }
  }
  CHECK(edge_length_share(m, 0.8f, 4.0f / 3.0f) > 0.85);
}

TEST_CASE("remesh: icosphere to a finer length, in band, deterministic, golden") {
  Mesh m = fixtures::icosphere(3);  // 1280 faces, edges ~0.15
  const TessellationStats s = remesh(m, 0.09f, 3);
  CHECK(validate(m).ok());
  CHECK(m.params().edge_length == 0.09f);
  CHECK(s.splits > 1000);
  const double share = edge_length_share(m, 0.8f, 4.0f / 3.0f);
  MESSAGE("faces " << m.face_count() << ", share in band " << share << ", splits " << s.splits
                   << ", collapses " << s.collapses << ", flips " << s.flips);
  CHECK(share >= 0.85);
  Mesh again = fixtures::icosphere(3);
  CHECK(remesh(again, 0.09f, 3) == s);
  CHECK(serialize(again) == serialize(m));
  // Regression golden (format v1): the remeshed icosphere above, projected onto the
  // input after each round (RemeshOptions::project, the default).
  CHECK(state_hash(m) == 0x64289c76384d87feull);
  // Without the projection: the tessellation alone, as before projection existed.
  Mesh plain = fixtures::icosphere(3);
  RemeshOptions no_projection;
  no_projection.project = false;
  CHECK(remesh(plain, 0.09f, 3, no_projection).projected == 0);
  CHECK(state_hash(plain) == 0xec8568d2eebd4dedull);
}

namespace {

// Every face of `out` faces the same way as the input surface where it lies (no
// fold-over from the projection): normal . normal of the input triangle closest to
// its centroid > 0.
std::size_t flipped_faces(const Mesh& out, const SurfaceProjector& in) {
  std::size_t flipped = 0;
  for (std::uint32_t i = 0; i < out.face_slots(); ++i) {
    if (!out.is_live(FaceId(i))) continue;
    const auto v = out.face_vertices(FaceId(i));
    const glm::dvec3 a(out.position(v[0])), b(out.position(v[1])), c(out.position(v[2]));
    const SurfaceProjector::Hit h = in.closest((a + b + c) / 3.0);
    const auto t = in.triangle(h.triangle);
    if (!(glm::dot(glm::cross(b - a, c - a), glm::cross(t[1] - t[0], t[2] - t[0])) > 0.0))
      ++flipped;
  }
  return flipped;
}

}  // namespace

TEST_CASE("remesh: projection keeps the result on the input surface (icosphere and sharp cube)") {
  // Distance of the output vertices to the input triangles, with and without the
  // projection; the unprojected result drifts (collapse midpoints, relaxation).
  for (const bool project : {true, false}) {
    Mesh m = fixtures::icosphere(4);  // 5120 faces, edges ~0.077
    const SurfaceProjector input(m);
    RemeshOptions o;
    o.project = project;
    const TessellationStats s = remesh(m, 0.05f, 3, o);
    REQUIRE(validate(m).ok());
    const SurfaceDistance d = distance_to_surface(m, input);
    MESSAGE("icosphere(4) -> L 0.05, project " << project << ": faces " << m.face_count()
                                               << ", max distance " << d.max << ", mean " << d.mean
                                               << ", moved " << s.projected);
    CHECK(d.vertices == m.vertex_count());
    if (project) {
      CHECK(s.projected > 0);
      CHECK(d.max <= 1e-6);  // float rounding of the projected points (unit sphere)
      CHECK(flipped_faces(m, input) == 0);
      CHECK(edge_length_share(m, 0.8f, 4.0f / 3.0f) >= 0.85);
    } else {
      CHECK(d.max > 1e-4);  // without it the surface drifts: the test above is not vacuous
    }
  }
  // A cube with sharp edges (primitive, edge length 0.2, half size 1) to 0.08.
  TessellationParams p;
  p.edge_length = 0.2f;
  imc::base::Result<Mesh> cube = make_primitive(Shape::cube, 1.0f, {}, p);
  REQUIRE(cube.ok());
  Mesh& m = cube.value();
  const SurfaceProjector input(m);
  (void)remesh(m, 0.08f, 3);
  REQUIRE(validate(m).ok());
  const SurfaceDistance d = distance_to_surface(m, input);
  MESSAGE("cube -> L 0.08: faces " << m.face_count() << ", max distance " << d.max << ", mean "
                                   << d.mean);
  CHECK(d.max <= 1e-6);
  CHECK(flipped_faces(m, input) == 0);
  // The sharp edges are still the cube's edges: both ends on two faces of the cube.
  std::uint32_t sharp = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (!m.is_live(h) || !m.is_sharp(h)) continue;
    ++sharp;
    for (const VertexId v : {m.origin(h), m.target(h)}) {
      const glm::vec3 q = glm::abs(m.position(v));
      const int on = (std::abs(q.x - 1.0f) < 1e-6f) + (std::abs(q.y - 1.0f) < 1e-6f) +
                     (std::abs(q.z - 1.0f) < 1e-6f);
      CHECK(on >= 2);
    }
  }
  CHECK(sharp >= 12 * 2 * 10);  // 12 edges of length 2 at L 0.08 (both half-edges)
}

TEST_CASE("remesh: border and sharp edges stay where they were") {
  Mesh g = fixtures::grid(8, 0.25f);  // 2 x 2 square
  for (std::uint32_t i = 0; i < g.vertex_slots(); ++i) {
    const glm::vec3 p = g.position(VertexId(i));
    g.set_position(VertexId(i), {p.x, 0.1f * p.x * p.z, p.z});
  }
  // A sharp line along x = 1.
  for (std::uint32_t z = 0; z < 8; ++z)
    g.set_sharp(g.find_halfedge(VertexId(z * 9 + 4), VertexId((z + 1) * 9 + 4)), true);
  (void)remesh(g, 0.12f, 3);
  CHECK(validate(g).ok());
  std::uint32_t sharp = 0;
  for (std::uint32_t i = 0; i < g.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (!g.is_live(h)) continue;
    if (g.is_border(h)) {
      for (VertexId v : {g.origin(h), g.target(h)}) {
        const glm::vec3 p = g.position(v);
        CHECK((p.x == 0.0f || p.x == 2.0f || p.z == 0.0f || p.z == 2.0f));
      }
    }
    if (g.is_sharp(h)) {
      ++sharp;
      CHECK(g.position(g.origin(h)).x == 1.0f);
    }
  }
  CHECK(sharp >= 2 * 8);
  CHECK(g.border_loops().size() == 1);
  CHECK(edge_length_share(g, 0.8f, 4.0f / 3.0f) > 0.8);
}
