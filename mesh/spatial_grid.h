// A uniform grid of cubes over the vertices of a mesh (thesis §3.5.7), kept up to date
// incrementally (insert / remove / move, or from the mesh's change journal), and a
// best-first search over it that the nearest-vertex and spotlight queries share.
// Owned by whoever picks (the master's input handling); not replicated state, but
// every query is a deterministic function of the vertex set (ties -> lower id).
// Single-threaded.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

class SpatialGrid {
 public:
  // Cubes of twice the preferred edge length hold a handful of surface vertices each.
  static float cell_size_for(float edge_length_m) { return 2.0f * edge_length_m; }

  explicit SpatialGrid(float cell_size);

  [[nodiscard]] float cell_size() const { return cell_; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] std::size_t cell_count() const { return cells_.size(); }
  [[nodiscard]] bool contains(VertexId v) const { return v.idx < where_.size() && where_[v.idx] != kNone; }

  void clear();
  // Adds v at p, or moves it there when already present.
  void insert(VertexId v, glm::vec3 p);
  void move(VertexId v, glm::vec3 p) { insert(v, p); }
  // No-op when v is absent.
  void remove(VertexId v);
  // All live vertices of `mesh` (non-isolated or not).
  void rebuild(const Mesh& mesh);
  // Applies what changed since `cursor` (see Mesh::changes_since): live vertices are
  // inserted or moved, deleted ones removed; `everything` rebuilds.
  void update(const Mesh& mesh, ChangeCursor& cursor);

  struct Best {
    VertexId vertex;  // invalid when nothing qualified
    double rating = std::numeric_limits<double>::infinity();
  };

  // Best-first search from `origin`: rate(p) returns a rating (smaller is better) or
  // +inf to reject, and must be >= distance(p, origin) * lower_weight; box_bound(lo,
  // hi) returns a lower bound of rate over a cell's box (or +inf to skip it). Cells are
  // visited in shells of growing Chebyshev distance until no unvisited cell can beat
  // the best; when that would touch more cells than exist, all cells are scanned.
  template <class Rate, class BoxBound>
  Best search(glm::dvec3 origin, double max_distance, double lower_weight, Rate&& rate, BoxBound&& box_bound) const;

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  struct Entry {
    glm::vec3 p;
    std::uint32_t id;
  };
  struct Cell {
    glm::ivec3 coord;
    std::vector<Entry> entries;
  };

  [[nodiscard]] glm::ivec3 coord_of(glm::dvec3 p) const;
  [[nodiscard]] std::uint32_t find_cell(glm::ivec3 c) const;  // kNone when absent
  std::uint32_t find_or_add_cell(glm::ivec3 c);
  void grow_table();

  template <class Rate>
  void scan_cell(const Cell& cell, Rate& rate, Best& best) const {
    for (const Entry& e : cell.entries) {
      const double r = rate(e.p);
      if (r < best.rating || (r == best.rating && r != std::numeric_limits<double>::infinity() && e.id < best.vertex.idx)) {
        best.rating = r;
        best.vertex = VertexId(e.id);
      }
    }
  }

  float cell_;
  double inv_cell_;
  std::size_t count_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> table_;  // open addressing: cell index + 1, 0 = empty
  std::vector<std::uint32_t> where_;  // vertex id -> cell index or kNone
};

template <class Rate, class BoxBound>
SpatialGrid::Best SpatialGrid::search(glm::dvec3 origin, double max_distance, double lower_weight, Rate&& rate,
                                      BoxBound&& box_bound) const {
  Best best;
  if (count_ == 0) return best;
  const double h = cell_;
  auto visit = [&](const Cell& cell) {
    const glm::dvec3 lo = glm::dvec3(cell.coord) * h;
    if (box_bound(lo, lo + h) > best.rating) return;
    scan_cell(cell, rate, best);
  };
  const glm::ivec3 c0 = coord_of(origin);
  // Cells in shell s: 1 for s = 0, else (2s+1)^3 - (2s-1)^3.
  std::size_t visited = 0;
  const std::size_t budget = cells_.size();
  for (long long s = 0;; ++s) {
    // Every point of a cell in shell s >= 1 is at least (s - 1) * h from origin.
    const double shell_min = s >= 1 ? static_cast<double>(s - 1) * h : 0.0;
    if (shell_min > max_distance || shell_min * lower_weight > best.rating) return best;
    const std::size_t shell_cells = s == 0 ? 1 : static_cast<std::size_t>(24 * s * s + 2);
    if (visited + shell_cells > budget) break;  // cheaper to scan every cell
    visited += shell_cells;
    const int si = static_cast<int>(s);
    for (int dx = -si; dx <= si; ++dx) {
      for (int dy = -si; dy <= si; ++dy) {
        const bool face = dx == -si || dx == si || dy == -si || dy == si;
        for (int dz = -si; dz <= si; dz += (face || si == 0) ? 1 : 2 * si) {
          const std::uint32_t c = find_cell(c0 + glm::ivec3(dx, dy, dz));
          if (c != kNone) visit(cells_[c]);
        }
      }
    }
  }
  for (const Cell& cell : cells_) visit(cell);
  return best;
}

}  // namespace imc::mesh
