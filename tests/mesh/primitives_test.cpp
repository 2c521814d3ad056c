// Primitives (mesh/primitives.h): names, argument errors, validity and closedness at
// many sizes, edge lengths against L, sharp edges, volumes, golden counts and hashes.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "mesh/primitives.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"

using namespace imc::mesh;

namespace {

TessellationParams params_l(float l) {
  TessellationParams p;
  p.edge_length = l;
  return p;
}

struct EdgeStats {
  std::uint32_t edges = 0, in_band = 0, sharp = 0;
  double min = 1e30, max = 0.0;
};

EdgeStats edge_stats(const Mesh& m) {
  EdgeStats s;
  const double l = m.params().edge_length;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (!m.is_live(h) || (!m.is_border(h) && m.mate(h).idx < i)) continue;
    const double len =
        glm::length(glm::dvec3(m.position(m.target(h))) - glm::dvec3(m.position(m.origin(h))));
    ++s.edges;
    s.min = std::min(s.min, len);
    s.max = std::max(s.max, len);
    if (len >= 0.8 * l && len <= 4.0 / 3.0 * l) ++s.in_band;
    if (m.is_sharp(h)) ++s.sharp;
  }
  return s;
}

// Signed volume by the divergence theorem: positive when every face faces outwards.
double volume(const Mesh& m) {
  double v = 0.0;
  for (std::uint32_t f = 0; f < m.face_slots(); ++f) {
    if (!m.is_live(FaceId(f))) continue;
    const auto t = m.face_vertices(FaceId(f));
    v += glm::dot(glm::dvec3(m.position(t[0])),
                  glm::cross(glm::dvec3(m.position(t[1])), glm::dvec3(m.position(t[2])))) /
         6.0;
  }
  return v;
}

}  // namespace

TEST_CASE("primitives: names round-trip and unknown names are refused") {
  for (Shape s : kAllShapes) CHECK(shape_from_name(shape_name(s)) == s);
  CHECK(shape_name(Shape::pyramid) == "pyramid");
  CHECK_FALSE(shape_from_name("Sphere").has_value());
  CHECK_FALSE(shape_from_name("").has_value());
  CHECK_FALSE(shape_from_name("torus").has_value());
}

TEST_CASE("primitives: bad arguments are errors naming the argument") {
  CHECK(make_primitive(Shape::cube, -1.0f, {}, params_l(0.05f)).error().message() ==
        "primitive cube: size_m must be finite and > 0, got -1");
  CHECK(make_primitive(Shape::sphere, NAN, {}, params_l(0.05f)).error().message() ==
        "primitive sphere: size_m must be finite and > 0, got nan");
  CHECK(make_primitive(Shape::cone, 1.0f, {}, params_l(0.0f)).error().message() ==
        "primitive cone: edge_length must be finite and > 0, got 0");
  CHECK(make_primitive(Shape::pyramid, 1.0f, {INFINITY, 0, 0}, params_l(0.05f)).error().message() ==
        "primitive pyramid: centre must be finite");
  CHECK(make_primitive(Shape::cylinder, 1000.0f, {}, params_l(0.001f)).error().message() ==
        "primitive cylinder: about 1.2683319e+14 faces exceed the limit of 4194304 (raise "
        "edge_length)");
  CHECK(make_landscape(1.0f, 0.0f, {}, params_l(0.05f)).error().message() ==
        "landscape: depth_m must be finite and > 0, got 0");
  CHECK(make_landscape(1e6f, 1e6f, {}, params_l(0.05f)).error().message() ==
        "landscape: about 1.0569427e+15 faces exceed the limit of 4194304 (raise edge_length)");
}

TEST_CASE("primitives: every shape is valid at every size; solids are closed and outward") {
  for (Shape s : kAllShapes)
    for (float r : {0.004f, 0.02f, 0.06f, 0.3f, 1.0f}) {
      CAPTURE(shape_name(s));
      CAPTURE(r);
      auto m = make_primitive(s, r, {0.5f, 1.0f, -2.0f}, params_l(0.05f));
      REQUIRE(m.ok());
      const auto report = validate(*m);
      CHECK_MESSAGE(report.ok(), report.text());
      const auto loops = m->border_loops().size();
      const EdgeStats e = edge_stats(*m);
      if (s == Shape::landscape) {
        CHECK(loops == 1);
        for (std::uint32_t f = 0; f < m->face_slots(); ++f) {  // every face looks up (+y)
          const auto t = m->face_vertices(FaceId(f));
          CHECK(glm::cross(m->position(t[1]) - m->position(t[0]),
                           m->position(t[2]) - m->position(t[0]))
                    .y > 0.0f);
        }
      } else {
        CHECK(loops == 0);
        // Euler characteristic of a sphere: V - E + F = 2.
        CHECK(static_cast<int>(m->vertex_count()) - static_cast<int>(e.edges) +
                  static_cast<int>(m->face_count()) ==
              2);
        CHECK(volume(*m) > 0.0);
      }
    }
}

TEST_CASE("primitives: edge lengths against L, sharp edges and volumes at r = 0.3, L = 0.05") {
  const double r = 0.3;
  struct Expect {
    Shape shape;
    double min_band_share;  // share of edges within [0.8 L, 4/3 L]
    std::uint32_t sharp;
    double volume;
    double volume_tol;
  };
  const double pi = 3.14159265358979;
  for (const Expect& x : {Expect{Shape::sphere, 1.0, 0, 4.0 / 3.0 * pi * r * r * r, 0.015},
                          Expect{Shape::cube, 1.0, 12 * 14, 8 * r * r * r, 1e-6},
                          Expect{Shape::pyramid, 1.0, 8 * 14, 8 * r * r * r / 3, 1e-6},
                          Expect{Shape::cylinder, 0.98, 2 * 38, pi * r * r * 2 * r, 0.01},
                          Expect{Shape::cone, 0.98, 38, pi * r * r * 2 * r / 3, 0.015},
                          Expect{Shape::landscape, 1.0, 0, 0.0, 1.0}}) {
    CAPTURE(shape_name(x.shape));
    auto m = make_primitive(x.shape, 0.3f, {}, params_l(0.05f));
    REQUIRE(m.ok());
    const EdgeStats e = edge_stats(*m);
    CHECK(static_cast<double>(e.in_band) / e.edges >= x.min_band_share);
    CHECK(e.min >= 0.6 * 0.05);
    CHECK(e.max <= 1.75 * 0.05);
    CHECK(e.sharp == x.sharp);
    if (x.shape != Shape::landscape)
      CHECK(volume(*m) == doctest::Approx(x.volume).epsilon(x.volume_tol));
  }
}

TEST_CASE("primitives: sharp edges are exactly the creases") {
  auto cube = make_primitive(Shape::cube, 0.3f, {}, params_l(0.05f));
  REQUIRE(cube.ok());
  for (std::uint32_t i = 0; i < cube->halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    const glm::vec3 a = cube->position(cube->origin(h)), b = cube->position(cube->target(h));
    // On a cube edge both ends have two coordinates at +-r, and the same two.
    int shared = 0;
    for (int k = 0; k < 3; ++k) shared += std::fabs(a[k]) == 0.3f && a[k] == b[k];
    CHECK(cube->is_sharp(h) == (shared >= 2));
  }
  auto sphere = make_primitive(Shape::sphere, 0.3f, {}, params_l(0.05f));
  for (std::uint32_t v = 0; v < sphere->vertex_slots(); ++v)
    CHECK(glm::length(glm::dvec3(sphere->position(VertexId(v)))) ==
          doctest::Approx(0.3).epsilon(1e-6));
}

TEST_CASE("primitives: golden counts, positions and state hashes") {
  struct Golden {
    Shape shape;
    std::uint32_t vertices, faces;
    std::uint64_t hash;
  };
  for (const Golden& g : {Golden{Shape::sphere, 492, 980, 0x1cc98ed8412f04a9ull},
                          Golden{Shape::cube, 1178, 2352, 0x7659cf8f8164716aull},
                          Golden{Shape::cylinder, 800, 1596, 0xd9fa05109f0a7df1ull},
                          Golden{Shape::cone, 441, 878, 0x7a0b70251d119f47ull},
                          Golden{Shape::pyramid, 590, 1176, 0xb479b06686513e7aull},
                          Golden{Shape::landscape, 225, 392, 0x24cd3b93f62f6ed9ull}}) {
    CAPTURE(shape_name(g.shape));
    auto m = make_primitive(g.shape, 0.3f, {}, params_l(0.05f));
    REQUIRE(m.ok());
    CHECK(m->vertex_count() == g.vertices);
    CHECK(m->face_count() == g.faces);
    CHECK(state_hash(*m) == g.hash);
    CHECK(full_state_hash(*m) == g.hash);
  }
  auto cube = make_primitive(Shape::cube, 0.3f, {1, 2, 3}, params_l(0.05f));
  CHECK(cube->position(VertexId(0)) == glm::vec3(0.7f, 1.7f, 2.7f));
  auto cone = make_primitive(Shape::cone, 0.3f, {}, params_l(0.05f));
  CHECK(cone->position(VertexId(0)) == glm::vec3(0.3f, -0.3f, 0.0f));
  auto land = make_landscape(1.0f, 0.5f, {0, 2, 0}, params_l(0.1f));
  REQUIRE(land.ok());
  // Steps of about 0.87 L = 0.087: round(1 / 0.087) = 11 across, round(0.5 / 0.087) = 6 deep.
  CHECK(land->vertex_count() == 12 * 7);
  CHECK(land->face_count() == 2 * 11 * 6);
  for (std::uint32_t v = 0; v < land->vertex_slots(); ++v)
    CHECK(land->position(VertexId(v)).y == 2.0f);
  CHECK(land->position(VertexId(0)) == glm::vec3(-0.5f, 2.0f, -0.25f));
  CHECK(land->uv(VertexId(0)) == glm::vec2(0.0f, 0.0f));
  CHECK(land->uv(VertexId(12 * 7 - 1)) == glm::vec2(1.0f, 0.5f));
}
