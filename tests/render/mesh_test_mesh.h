// A procedural imc::mesh::Mesh for the render tests, built through the mesh API
// (Mesh::from_triangles): an n x n height-field grid with colours and uvs.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <doctest/doctest.h>

#include "mesh/mesh.h"

namespace imc::render::test {

template <class Height>
mesh::Mesh grid_mesh(int n, float half, Height height) {
  std::vector<glm::vec3> pos;
  std::vector<std::uint32_t> idx;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float x = -half + 2.0f * half * float(i) / float(n),
                  z = -half + 2.0f * half * float(j) / float(n);
      pos.emplace_back(x, height(x, z), z);
    }
  }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Counter-clockwise seen from +y.
      idx.insert(idx.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1),
                             at(i + 1, j)});
    }
  }
  auto built = mesh::Mesh::from_triangles(pos, idx);
  REQUIRE_MESSAGE(built.ok(), built.error());
  mesh::Mesh m = std::move(*built);
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
    const glm::vec3 p = m.position(mesh::VertexId(v));
    m.set_color(mesh::VertexId(v), {0.5f + 0.4f * std::sin(p.x * 3.0f), 0.6f,
                                    0.5f + 0.4f * std::cos(p.z * 3.0f), 1.0f});
    m.set_uv(mesh::VertexId(v), {p.x * 2.0f, p.z * 2.0f});
  }
  return m;
}

}  // namespace imc::render::test
