// The mesh's GPU buffers follow its change journal: a local edit re-sends only the
// corners around it, a colour edit only colour bytes, and after any sequence of edits
// the GPU copy equals a fresh full build.
#include "render/mesh_surface.h"

#include <random>

#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "mesh_test_mesh.h"

namespace imc::render {
namespace {

mesh::Mesh wavy(int n) {
  return test::grid_mesh(n, 0.8f, [](float x, float z) {
    return 0.8f + 0.1f * std::sin(x * 4.0f) * std::cos(z * 3.0f);
  });
}

}  // namespace

TEST_CASE("the first sync builds every face's corners from the mesh") {
  test::offscreen().context().make_current();
  const mesh::Mesh m = wavy(10);
  MeshSurface surface;
  SurfaceBuffers buffers;
  const SyncStats s = surface.sync(m, buffers);
  CHECK(s.rebuilt);
  REQUIRE(surface.capacity_faces() >= m.face_slots());
  const auto hs = m.face_halfedges(mesh::FaceId(7));
  for (int k = 0; k < 3; ++k) {
    CHECK(surface.arrays().positions[21 + std::size_t(k)] ==
          m.position(m.origin(hs[std::size_t(k)])));
    CHECK(surface.arrays().colors[21 + std::size_t(k)] == m.color(m.origin(hs[std::size_t(k)])));
  }
  // No normals computed yet: corners get their wedge normal (upward on this grid).
  CHECK(surface.arrays().normals[21].y > 0.9f);
  // Nothing changed: nothing sent.
  buffers.reset_stats();
  const SyncStats again = surface.sync(m, buffers);
  CHECK_FALSE(again.rebuilt);
  CHECK(buffers.stats().total() == 0);
}

TEST_CASE("a colour-only edit sends only the colours of the faces around the vertex") {
  test::offscreen().context().make_current();
  mesh::Mesh m = wavy(10);
  MeshSurface surface;
  SurfaceBuffers buffers;
  surface.sync(m, buffers);
  buffers.reset_stats();
  const mesh::VertexId v(5 * 11 + 5);  // an interior vertex: 6 faces around it
  m.set_color(v, {1.0f, 0.0f, 0.0f, 1.0f});
  const SyncStats s = surface.sync(m, buffers);
  CHECK_FALSE(s.rebuilt);
  CHECK(s.faces_changed == 6);
  CHECK(buffers.stats().position_bytes == 0);
  CHECK(buffers.stats().normal_bytes == 0);
  CHECK(buffers.stats().uv_bytes == 0);
  CHECK(buffers.stats().color_bytes == 6 * 3 * sizeof(glm::vec4));
}

TEST_CASE("moving one vertex re-sends a small neighbourhood, not the mesh") {
  test::offscreen().context().make_current();
  mesh::Mesh m = wavy(40);
  MeshSurface surface;
  SurfaceBuffers buffers;
  surface.sync(m, buffers);
  const std::size_t full = buffers.stats().total();
  buffers.reset_stats();
  const mesh::VertexId v(20 * 41 + 20);
  m.set_position(v, m.position(v) + glm::vec3(0.0f, 0.05f, 0.0f));
  const SyncStats s = surface.sync(m, buffers);
  CHECK_FALSE(s.rebuilt);
  CHECK(buffers.stats().position_bytes == 6 * 3 * sizeof(glm::vec3));
  CHECK(buffers.stats().color_bytes == 0);
  CHECK(buffers.stats().total() * 100 < full);
}

TEST_CASE("after random edits and growth the GPU copy equals a fresh build") {
  test::offscreen().context().make_current();
  mesh::Mesh m = wavy(12);
  MeshSurface surface;
  SurfaceBuffers buffers;
  surface.sync(m, buffers);
  std::mt19937 rng(1234);
  std::uniform_int_distribution<std::uint32_t> pick(0, m.vertex_slots() - 1);
  std::uniform_real_distribution<float> jitter(-0.02f, 0.02f);
  for (int round = 0; round < 20; ++round) {
    for (int e = 0; e < 5; ++e) {
      const mesh::VertexId v(pick(rng));
      if (rng() % 2 == 0)
        m.set_position(v, m.position(v) + glm::vec3(jitter(rng), jitter(rng), jitter(rng)));
      else
        m.set_color(v, {jitter(rng) + 0.5f, 0.2f, 0.9f, 1.0f});
      m.set_normal(m.halfedge(v), glm::normalize(glm::vec3(jitter(rng), 1.0f, jitter(rng))));
    }
    surface.sync(m, buffers);
  }
  // A new triangle on the border appends a face slot inside the spare capacity.
  const mesh::VertexId extra = m.add_vertex({-0.9f, 0.8f, -0.9f});
  REQUIRE(m.add_face(mesh::VertexId(0), mesh::VertexId(1), extra).ok());
  const SyncStats grown = surface.sync(m, buffers);
  CHECK_FALSE(grown.rebuilt);
  MeshSurface fresh_surface;
  SurfaceBuffers fresh;
  fresh_surface.sync(m, fresh);
  REQUIRE(fresh.corners() != 0);
  // The capacities differ (the fresh one is sized for the grown mesh): compare the
  // corners of every face slot.
  const std::size_t corners = std::size_t(m.face_slots()) * 3;
  for (SurfaceAttribute attr : {SurfaceAttribute::position, SurfaceAttribute::normal,
                                SurfaceAttribute::color, SurfaceAttribute::uv}) {
    const std::vector<float> a = buffers.read_back(attr), b = fresh.read_back(attr);
    const std::size_t width = a.size() / buffers.corners();
    CAPTURE(int(attr));
    CHECK(std::vector<float>(a.begin(), a.begin() + std::ptrdiff_t(corners * width)) ==
          std::vector<float>(b.begin(), b.begin() + std::ptrdiff_t(corners * width)));
  }
}

}  // namespace imc::render
