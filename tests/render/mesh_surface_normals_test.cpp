// A mesh whose corner normals nobody maintains (the replicated Scene's) still shades
// smoothly with its sharp edges kept: MeshSurface derives each missing corner normal
// from its wedge, equal to what mesh/normals would store, and keeps them current.
#include <cmath>

#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "mesh/normals.h"
#include "mesh_test_mesh.h"
#include "render/mesh_surface.h"

namespace imc::render {

TEST_CASE("missing corner normals are derived from their wedge, as mesh/normals computes them") {
  test::offscreen().context().make_current();
  mesh::Mesh plain = test::grid_mesh(
      8, 0.8f, [](float x, float z) { return 0.3f * std::sin(x * 3.0f) + 0.2f * z * z; });
  // A crease: the edges of one grid column are sharp, so corners either side differ.
  for (std::uint32_t h = 0; h < plain.halfedge_slots(); ++h) {
    const mesh::HalfEdgeId e(h);
    if (!plain.is_live(e)) continue;
    const glm::vec3 a = plain.position(plain.origin(e)), b = plain.position(plain.target(e));
    if (std::abs(a.x - 0.0f) < 1e-4f && std::abs(b.x - 0.0f) < 1e-4f) plain.set_sharp(e, true);
  }
  mesh::Mesh stored = plain;
  mesh::compute_normals(stored);
  MeshSurface derived_surface, stored_surface;
  SurfaceBuffers b1, b2;
  (void)derived_surface.sync(plain, b1);
  (void)stored_surface.sync(stored, b2);
  const auto& d = derived_surface.arrays().normals;
  const auto& s = stored_surface.arrays().normals;
  REQUIRE(d.size() == s.size());
  std::size_t differing_corners_at_crease = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    CHECK(d[i].x == doctest::Approx(s[i].x).epsilon(1e-6));
    CHECK(d[i].y == doctest::Approx(s[i].y).epsilon(1e-6));
    CHECK(d[i].z == doctest::Approx(s[i].z).epsilon(1e-6));
  }
  // Smooth: corners of one vertex in two faces of the same wedge share a normal, unlike
  // face normals; across the crease they differ.
  for (std::uint32_t v = 0; v < plain.vertex_slots(); ++v) {
    const mesh::VertexId id(v);
    if (!plain.is_live(id) || plain.is_border(id) || std::abs(plain.position(id).x) > 1e-4f)
      continue;
    glm::vec3 first{0.0f};
    bool have = false;
    plain.for_each_outgoing(id, [&](mesh::HalfEdgeId h) {
      const glm::vec3 n = stored.normal(h);
      if (!have)
        first = n, have = true;
      else if (glm::length(n - first) > 1e-3f)
        ++differing_corners_at_crease;
    });
  }
  CHECK(differing_corners_at_crease > 0);
}

}  // namespace imc::render
