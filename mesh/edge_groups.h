// EdgeGroups: the undirected edges of an indexed triangle list, found with counting
// sorts instead of a hash table, so batch construction (Mesh::from_triangles) and file
// import (build_mesh's manifold filter) touch memory in vertex order. Corner c of the
// list is the half-edge indices[c] -> indices[next(c)] (next: the following corner of
// the same triangle). Half-edges are grouped by their edge {min, max}; groups are
// ordered by (min, max), the half-edges in a group by corner. Plain values, no
// threads, deterministic.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace imc::mesh {

struct EdgeGroups {
  // Corners sorted by (min vertex, max vertex, corner): one edge's are adjacent.
  std::vector<std::uint32_t> corners;
  // Edge e's corners are corners[first[e] .. first[e + 1]); first.size() = edges + 1.
  std::vector<std::uint32_t> first;
  // Corner -> its edge.
  std::vector<std::uint32_t> edge_of;

  [[nodiscard]] std::uint32_t edge_count() const {
    return static_cast<std::uint32_t>(first.size() - 1);
  }
};

// The target of corner c's half-edge.
[[nodiscard]] inline std::uint32_t corner_target(std::span<const std::uint32_t> indices,
                                                 std::uint32_t c) {
  return indices[c - c % 3 + (c % 3 + 1) % 3];
}

// Requires indices.size() % 3 == 0, every index < vertex_count, and fewer than 2^32
// corners (the callers check).
[[nodiscard]] EdgeGroups group_edges(std::span<const std::uint32_t> indices,
                                     std::uint32_t vertex_count);

}  // namespace imc::mesh
