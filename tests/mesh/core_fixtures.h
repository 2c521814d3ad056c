// Test and benchmark fixtures for the mesh core: small meshes built from indexed
// triangle lists (grid with a border, tetrahedron, icosphere by midpoint subdivision)
// (tests draw their random numbers from base/rng.h). Test-only code.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/mesh.h"

namespace imc::mesh::fixtures {

// n x n quads in the xz plane, each split in two, spacing `step`; border all round.
inline Mesh grid(std::uint32_t n, float step = 1.0f) {
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  for (std::uint32_t z = 0; z <= n; ++z)
    for (std::uint32_t x = 0; x <= n; ++x)
      p.emplace_back(static_cast<float>(x) * step, 0.0f, static_cast<float>(z) * step);
  auto at = [n](std::uint32_t x, std::uint32_t z) { return z * (n + 1) + x; };
  for (std::uint32_t z = 0; z < n; ++z)
    for (std::uint32_t x = 0; x < n; ++x) {
      // ccw seen from +y: (x,z) -> (x,z+1) -> (x+1,z) ...
      idx.insert(idx.end(), {at(x, z), at(x, z + 1), at(x + 1, z)});
      idx.insert(idx.end(), {at(x + 1, z), at(x, z + 1), at(x + 1, z + 1)});
    }
  TessellationParams tp;
  tp.edge_length = step;
  return std::move(Mesh::from_triangles(p, idx, tp).value());
}

inline Mesh tetrahedron() {
  const std::vector<glm::vec3> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const std::vector<std::uint32_t> idx{0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
  return std::move(Mesh::from_triangles(p, idx).value());
}

// Unit icosphere: 20 * 4^level faces; positions normalised with sqrt only.
inline void icosphere_arrays(std::uint32_t level, std::vector<glm::vec3>& p,
                             std::vector<std::uint32_t>& idx) {
  const float t = 1.6180339887498949f;
  p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  idx = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
         4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
         6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  for (auto& q : p) q = glm::normalize(q);
  for (std::uint32_t l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(glm::normalize((p[a] + p[b]) * 0.5f));
      const auto id = static_cast<std::uint32_t>(p.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::uint32_t> out;
    out.reserve(idx.size() * 4);
    for (std::size_t f = 0; f < idx.size(); f += 3) {
      const std::uint32_t a = idx[f], b = idx[f + 1], c = idx[f + 2];
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      out.insert(out.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    idx = std::move(out);
  }
}

inline Mesh icosphere(std::uint32_t level, float radius = 1.0f) {
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  icosphere_arrays(level, p, idx);
  for (auto& q : p) q *= radius;
  return std::move(Mesh::from_triangles(p, idx).value());
}

}  // namespace imc::mesh::fixtures
