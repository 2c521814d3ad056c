// A uniform grid of cubes over the vertices of a mesh (thesis §3.5.7), kept up to date
// incrementally (insert / remove / move, or from the mesh's change journal), and a
// best-first search over it that the nearest-vertex and spotlight queries share.
// Owned by whoever picks (the master's input handling); not replicated state, but
// every query is a deterministic function of the vertex set (ties -> lower id).
// Single-threaded.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

// A search result: the best vertex and its rating.
struct SpatialGridBest {
  VertexId vertex;  // invalid when nothing qualified
  double rating = std::numeric_limits<double>::infinity();
};

class SpatialGrid {
 public:
  // Cubes of six preferred edge lengths: ~50 surface vertices each. Measured at 1M
  // vertices (bench/mesh_picking_bench.cpp) against 2L and 4L: fastest for near, far
  // and spotlight queries alike, because lookups, not vertex tests, dominate.
  static float cell_size_for(float edge_length_m) { return 6.0f * edge_length_m; }
  // Levels of coarser cells above the vertex cells (each 2x per axis): an implicit
  // octree of vertex counts that the search descends (thesis §3.5.7 suggests one).
  static constexpr int kLevels = 10;
  // A search starts at the finest level with at most this many (occupied) cells.
  static constexpr std::size_t kStartCells = 16;

  explicit SpatialGrid(float cell_size);

  [[nodiscard]] float cell_size() const { return cell_; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] std::size_t cell_count() const { return cells_.size(); }
  [[nodiscard]] bool contains(VertexId v) const {
    return v.idx < where_.size() && where_[v.idx] != kNone;
  }

  void clear();
  // Adds v at p, or moves it there when already present.
  void insert(VertexId v, glm::vec3 p);
  void move(VertexId v, glm::vec3 p) { insert(v, p); }
  // No-op when v is absent.
  void remove(VertexId v);
  // All live vertices of `mesh` (isolated ones too).
  void rebuild(const Mesh& mesh);
  // Applies what changed since `cursor` (see Mesh::changes_since): live vertices are
  // inserted or moved, deleted ones removed; `everything` rebuilds.
  void update(const Mesh& mesh, ChangeCursor& cursor);

  // At namespace scope (SpatialGridBest) so it can be a default argument below: clang
  // refuses a nested class's default member initializers inside its enclosing class.
  using Best = SpatialGridBest;

  // Best-first search: rate(p) returns a rating (smaller is better) or +inf to reject;
  // box_bound(lo, hi) returns a lower bound of rate over a box, or +inf when no point
  // in it qualifies. Cells are expanded from the coarsest level down in order of their
  // bound until no cell can beat the best; ties go to the lower vertex id, so the
  // result is that of a brute-force scan. When rate(p) >= |p - hint| * hint_weight
  // for every p (hint_weight > 0), the 27 cells around `hint` are scanned first and
  // the search ends there if nothing outside them can do better.
  // `seed`, when valid, must be a vertex of the grid with its rating (e.g. from
  // scan_ray): it only lets the search prune earlier, the result is the same.
  template <class Rate, class BoxBound>
  Best search(Rate&& rate, BoxBound&& box_bound, glm::dvec3 hint = glm::dvec3(0.0),
              double hint_weight = 0.0, Best seed = {}) const;

  // Rates the vertices of the vertex cells a ray passes (3D DDA from `origin` along
  // unit `dir`, up to `max_t` or `max_cells` cells), stopping `extra` cells after the
  // first non-empty one; the best goes into `best` (ties: lower id). A cheap first
  // candidate for search() when the best vertex is likely near the ray.
  template <class Rate>
  void scan_ray(glm::dvec3 origin, glm::dvec3 dir, double max_t, Rate&& rate, Best& best,
                int max_cells = 256, int extra = 1) const;

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  static constexpr std::uint32_t kOutlier = 0xFFFFFFFEu;  // in outliers_
  static constexpr int kCoordLimit = 1 << 20;             // cells per axis and side
  struct Entry {
    glm::vec3 p;
    std::uint32_t id;
  };
  // A cell's vertices: the first kInline stored in place, so a query touches one
  // cache line pair per cell instead of chasing a heap pointer.
  class EntryList {
   public:
    static constexpr std::uint32_t kInline = 6;
    [[nodiscard]] std::uint32_t size() const { return size_; }
    Entry& operator[](std::uint32_t i) { return i < kInline ? inline_[i] : more_[i - kInline]; }
    const Entry& operator[](std::uint32_t i) const {
      return i < kInline ? inline_[i] : more_[i - kInline];
    }
    void push_back(const Entry& e) {
      if (size_ < kInline)
        inline_[size_] = e;
      else
        more_.push_back(e);
      ++size_;
    }
    // Swap-removes the entry of vertex `id` (order inside a cell is irrelevant).
    void erase_id(std::uint32_t id) {
      for (std::uint32_t k = 0; k < size_; ++k) {
        if ((*this)[k].id != id) continue;
        (*this)[k] = (*this)[size_ - 1];
        if (size_ > kInline) more_.pop_back();
        --size_;
        return;
      }
    }

   private:
    std::uint32_t size_ = 0;
    Entry inline_[kInline]{};
    std::vector<Entry> more_;
  };
  struct Cell {
    glm::ivec3 coord;
    EntryList entries;
  };
  // Coordinates -> index, open addressing (index + 1 in the table, 0 = empty).
  struct CoordTable {
    struct Slot {
      glm::ivec3 coord;
      std::uint32_t index_plus_1;  // 0 = empty
    };
    std::vector<glm::ivec3> coords;
    std::vector<Slot> slots;  // the coordinate beside the index: one cache line per probe
    [[nodiscard]] std::uint32_t find(glm::ivec3 c) const;
    std::uint32_t find_or_add(glm::ivec3 c);
    void reset();
  };
  struct Level {
    CoordTable table;
    std::vector<std::uint32_t> counts;  // vertices below each coarse cell
  };
  struct Node {
    double bound;
    int level;  // 0: a vertex cell
    glm::ivec3 coord;
    bool operator>(const Node& o) const { return bound > o.bound; }
  };

  // False for non-finite positions and those beyond kCoordLimit cells (outliers).
  [[nodiscard]] bool coord_of(glm::vec3 p, glm::ivec3& c) const;
  // Vertices below the cell (level 0: in it).
  [[nodiscard]] std::uint32_t count_at(int level, glm::ivec3 c, std::uint32_t* cell_index) const;
  void add_counts(glm::ivec3 c, int from_level, int delta);

  template <class Rate>
  void scan_cell(const Cell& cell, Rate& rate, Best& best) const {
    for (std::uint32_t k = 0; k < cell.entries.size(); ++k) {
      const Entry& e = cell.entries[k];
      const double r = rate(e.p);
      if (r < best.rating || (r == best.rating && r != std::numeric_limits<double>::infinity() &&
                              e.id < best.vertex.idx)) {
        best.rating = r;
        best.vertex = VertexId(e.id);
      }
    }
  }

  float cell_;
  double inv_cell_;
  std::size_t count_ = 0;
  CoordTable cell_table_;
  std::vector<Cell> cells_;
  Level levels_[kLevels];             // levels_[k - 1] holds cells of size cell_ * 2^k
  std::vector<std::uint32_t> where_;  // vertex id -> cell index, kOutlier or kNone
  std::vector<Entry> outliers_;       // rated on every search (normally empty)
};

template <class Rate>
void SpatialGrid::scan_ray(glm::dvec3 origin, glm::dvec3 dir, double max_t, Rate&& rate, Best& best,
                           int max_cells, int extra) const {
  glm::ivec3 c;
  if (count_ == 0 || !coord_of(glm::vec3(origin), c)) return;
  const double h = cell_;
  glm::ivec3 step(0);
  glm::dvec3 t_next(std::numeric_limits<double>::infinity()),
      t_delta(std::numeric_limits<double>::infinity());
  for (int k = 0; k < 3; ++k) {
    if (dir[k] > 0.0) {
      step[k] = 1;
      t_next[k] = ((c[k] + 1) * h - origin[k]) / dir[k];
      t_delta[k] = h / dir[k];
    } else if (dir[k] < 0.0) {
      step[k] = -1;
      t_next[k] = (c[k] * h - origin[k]) / dir[k];
      t_delta[k] = -h / dir[k];
    }
  }
  int left = -1;  // cells still to scan after the first non-empty one
  for (int i = 0; i < max_cells && left != 0; ++i) {
    if (std::abs(c.x) >= kCoordLimit || std::abs(c.y) >= kCoordLimit ||
        std::abs(c.z) >= kCoordLimit)
      return;
    std::uint32_t cell = kNone;
    if (count_at(0, c, &cell) != 0) {
      scan_cell(cells_[cell], rate, best);
      if (left < 0) left = extra + 1;
    }
    if (left > 0) --left;
    const int k = t_next.x <= t_next.y && t_next.x <= t_next.z ? 0 : t_next.y <= t_next.z ? 1 : 2;
    if (!(t_next[k] <= max_t)) return;
    c[k] += step[k];
    t_next[k] += t_delta[k];
  }
}

template <class Rate, class BoxBound>
SpatialGrid::Best SpatialGrid::search(Rate&& rate, BoxBound&& box_bound, glm::dvec3 hint,
                                      double hint_weight, Best seed) const {
  Best best = seed;
  if (count_ == 0) return Best{};
  for (const Entry& e : outliers_) {
    const double r = rate(e.p);
    if (r < best.rating || (r == best.rating && r != std::numeric_limits<double>::infinity() &&
                            e.id < best.vertex.idx)) {
      best = {VertexId(e.id), r};
    }
  }
  glm::ivec3 c0;
  if (hint_weight > 0.0 && coord_of(glm::vec3(hint), c0)) {
    // The hint's own cell first, then only the neighbours that could still win.
    std::uint32_t cell = kNone;
    if (count_at(0, c0, &cell) != 0) scan_cell(cells_[cell], rate, best);
    const double h = cell_;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const glm::ivec3 c = c0 + glm::ivec3(dx, dy, dz);
          if ((dx | dy | dz) == 0) continue;
          const glm::dvec3 lo = glm::dvec3(c) * h;
          const double b = box_bound(lo, lo + h);
          if (b == std::numeric_limits<double>::infinity() || b > best.rating) continue;
          if (count_at(0, c, &cell) != 0) scan_cell(cells_[cell], rate, best);
        }
      }
    }
    // Every point outside the 3x3x3 block is at least `gap` from the hint.
    const glm::dvec3 lo = glm::dvec3(c0 - 1) * static_cast<double>(cell_);
    const glm::dvec3 hi = glm::dvec3(c0 + 2) * static_cast<double>(cell_);
    const glm::dvec3 g = glm::min(hint - lo, hi - hint);
    const double gap = std::min(g.x, std::min(g.y, g.z));
    if (best.rating < gap * hint_weight) return best;
  }
  std::vector<Node> heap;  // min-heap on bound
  auto push = [&](int level, glm::ivec3 c) {
    const double size = static_cast<double>(cell_) * static_cast<double>(1 << level);
    const glm::dvec3 lo = glm::dvec3(c) * size;
    const double b = box_bound(lo, lo + size);
    if (b == std::numeric_limits<double>::infinity() || b > best.rating) return;
    heap.push_back({b, level, c});
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  };
  // Start from the finest level with at most kStartCells cells instead of the top:
  // the levels above would only be opened one by one on the way down (any complete
  // cover of the vertices gives the same result).
  int start = kLevels;
  while (start > 1 && levels_[start - 2].counts.size() <= kStartCells) --start;
  const Level& top = levels_[start - 1];
  for (std::size_t k = 0; k < top.counts.size(); ++k) {
    if (top.counts[k] != 0) push(start, top.table.coords[k]);
  }
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const Node n = heap.back();
    heap.pop_back();
    if (n.bound > best.rating) break;
    if (n.level == 0) {
      std::uint32_t cell = kNone;
      if (count_at(0, n.coord, &cell) != 0) scan_cell(cells_[cell], rate, best);
      continue;
    }
    // The bound first: it is cheaper than the table lookup and rejects most children.
    const double size = static_cast<double>(cell_) * static_cast<double>(1 << (n.level - 1));
    for (int child = 0; child < 8; ++child) {
      const glm::ivec3 c = n.coord * 2 + glm::ivec3(child & 1, (child >> 1) & 1, (child >> 2) & 1);
      const glm::dvec3 lo = glm::dvec3(c) * size;
      const double b = box_bound(lo, lo + size);
      if (b == std::numeric_limits<double>::infinity() || b > best.rating) continue;
      if (count_at(n.level - 1, c, nullptr) == 0) continue;
      heap.push_back({b, n.level - 1, c});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }
  return best;
}

}  // namespace imc::mesh
