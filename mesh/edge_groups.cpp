// group_edges: a counting sort of the corners by their edge's smaller vertex, then a
// small sort per vertex by (larger vertex, corner).
#include "mesh/edge_groups.h"

#include <algorithm>

namespace imc::mesh {

EdgeGroups group_edges(std::span<const std::uint32_t> indices, std::uint32_t vertex_count) {
  const auto n = static_cast<std::uint32_t>(indices.size());
  std::vector<std::uint32_t> start(std::size_t{vertex_count} + 1, 0);
  for (std::uint32_t c = 0; c < n; ++c)
    ++start[std::min(indices[c], corner_target(indices, c)) + 1];
  for (std::uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<std::uint64_t> keyed(n);  // (max vertex << 32) | corner, by min vertex
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t c = 0; c < n; ++c) {
      const std::uint32_t a = indices[c], b = corner_target(indices, c);
      keyed[fill[std::min(a, b)]++] = (std::uint64_t{std::max(a, b)} << 32) | c;
    }
  }
  EdgeGroups g;
  g.corners.resize(n);
  g.edge_of.resize(n);
  g.first.reserve(n / 2 + 2);
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    const auto begin = keyed.begin() + start[v], end = keyed.begin() + start[v + 1];
    std::sort(begin, end);
    for (auto it = begin; it != end; ++it) {
      const auto at = static_cast<std::uint32_t>(it - keyed.begin());
      if (it == begin || (*it >> 32) != (it[-1] >> 32)) g.first.push_back(at);
      const auto c = static_cast<std::uint32_t>(*it & 0xFFFFFFFFu);
      g.corners[at] = c;
      g.edge_of[c] = static_cast<std::uint32_t>(g.first.size() - 1);
    }
  }
  g.first.push_back(n);
  return g;
}

}  // namespace imc::mesh
