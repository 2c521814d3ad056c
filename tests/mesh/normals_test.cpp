// Corner normals (mesh/normals.h): split across sharp edges, shared across smooth ones,
// the incremental update equals the full recomputation, dihedral re-detection.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/rng.h"
#include "mesh/normals.h"
#include "mesh/primitives.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

Mesh shape(Shape s) {
  TessellationParams p;
  p.edge_length = 0.05f;
  return std::move(make_primitive(s, 0.3f, {}, p).value());
}

bool near(glm::vec3 a, glm::vec3 b, float eps) {
  return glm::length(a - b) <= eps;
}

}  // namespace

TEST_CASE("normals: a cube's corners take their own side's normal (split at sharp edges)") {
  Mesh m = shape(Shape::cube);
  compute_normals(m);
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    CHECK(near(m.normal(h), face_normal(m, m.face(h)), 1e-6f));
  }
}

TEST_CASE("normals: smooth fans share one normal bit for bit; a sphere's point outwards") {
  Mesh m = shape(Shape::sphere);
  compute_normals(m);
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
    const VertexId id(v);
    const glm::vec3 first = m.normal(m.halfedge(id));
    m.for_each_outgoing(id, [&](HalfEdgeId h) { CHECK(m.normal(h) == first); });
    CHECK(glm::dot(first, glm::normalize(m.position(id))) > 0.995f);
  }
}

TEST_CASE("normals: a cylinder's rim vertices have one normal per side of the crease") {
  Mesh m = shape(Shape::cylinder);
  compute_normals(m);
  std::uint32_t rim = 0;
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
    const VertexId id(v);
    std::vector<glm::vec3> distinct;
    m.for_each_outgoing(id, [&](HalfEdgeId h) {
      if (std::find(distinct.begin(), distinct.end(), m.normal(h)) == distinct.end())
        distinct.push_back(m.normal(h));
    });
    const glm::vec3 p = m.position(id);
    if (std::fabs(p.y) == 0.3f && std::fabs(glm::length(glm::vec2(p.x, p.z)) - 0.3f) < 1e-5f) {
      ++rim;
      REQUIRE(distinct.size() == 2);
      const float cap_dot =
          std::fabs(distinct[0].y) > std::fabs(distinct[1].y) ? distinct[0].y : distinct[1].y;
      CHECK(std::fabs(cap_dot) > 0.999f);
    } else {
      CHECK(distinct.size() == 1);
    }
  }
  CHECK(rim == 2 * 38);
}

TEST_CASE("normals: border fans on a grid are one wedge pointing up") {
  Mesh m = fixtures::grid(4);
  compute_normals(m);
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i)
    CHECK(m.normal(HalfEdgeId(i)) == glm::vec3(0, 1, 0));
}

TEST_CASE("normals: the incremental update equals a full recomputation and stays local") {
  Mesh m = shape(Shape::sphere);
  ChangeCursor cursor;
  CHECK(update_normals(m, cursor) == m.vertex_count());  // a new cursor sees everything
  CHECK(update_normals(m, cursor) == 0);
  imc::base::Rng rng(7);
  for (int round = 0; round < 20; ++round) {
    for (int k = 0; k < 3; ++k) {
      const VertexId v(rng.below(m.vertex_slots()));
      m.set_position(v, m.position(v) * (0.9f + 0.2f * rng.unit()));
    }
    const std::uint32_t redone = update_normals(m, cursor);
    CHECK(redone > 0);
    CHECK(redone <= 3 * 8);  // the moved vertices and their neighbours only
    Mesh full = m;
    compute_normals(full);
    for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i)
      CHECK(m.normal(HalfEdgeId(i)) == full.normal(HalfEdgeId(i)));
  }
}

TEST_CASE("normals: sharp edges re-detected by dihedral angle around given vertices") {
  Mesh m = shape(Shape::cube);
  std::vector<VertexId> all;
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) all.push_back(VertexId(v));
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) m.set_sharp(HalfEdgeId(i), false);
  CHECK(mark_sharp_edges_around(m, all, 40.0f) == 12 * 14);
  CHECK(mark_sharp_edges_around(m, all, 95.0f) == 0);  // 90 degree creases stay smooth
  Mesh s = shape(Shape::sphere);
  CHECK(mark_sharp_edges_around(s, std::vector<VertexId>{VertexId(0), VertexId(1)}, 20.0f) == 0);
  Mesh g = fixtures::grid(2);
  CHECK_FALSE(exceeds_dihedral(g, g.halfedge(VertexId(0)), 0.99f));  // border edge
}
