// SpatialGrid storage: vertex cells in a vector behind an open-addressing table, a
// count per coarser cell on each level, each vertex's cell for O(cell size) removal.
#include "mesh/spatial_grid.h"

namespace imc::mesh {
namespace {

std::size_t hash_coord(glm::ivec3 c) {
  const auto x = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x));
  const auto y = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y));
  const auto z = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z));
  const std::uint64_t key = ((x & 0x1FFFFF) << 42) | ((y & 0x1FFFFF) << 21) | (z & 0x1FFFFF);
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32);
}

}  // namespace

std::uint32_t SpatialGrid::CoordTable::find(glm::ivec3 c) const {
  if (slots.empty()) return kNone;
  const std::size_t mask = slots.size() - 1;
  for (std::size_t i = hash_coord(c) & mask;; i = (i + 1) & mask) {
    const Slot& s = slots[i];
    if (s.index_plus_1 == 0) return kNone;
    if (s.coord == c) return s.index_plus_1 - 1;
  }
}

std::uint32_t SpatialGrid::CoordTable::find_or_add(glm::ivec3 c) {
  const std::uint32_t found = find(c);
  if (found != kNone) return found;
  auto place = [](std::vector<Slot>& table, glm::ivec3 coord, std::uint32_t index_plus_1) {
    const std::size_t mask = table.size() - 1;
    std::size_t i = hash_coord(coord) & mask;
    while (table[i].index_plus_1 != 0) i = (i + 1) & mask;
    table[i] = {coord, index_plus_1};
  };
  if ((coords.size() + 1) * 2 > slots.size()) {
    std::vector<Slot> grown(slots.empty() ? 64 : slots.size() * 2, Slot{glm::ivec3(0), 0});
    for (std::uint32_t k = 0; k < coords.size(); ++k) place(grown, coords[k], k + 1);
    slots = std::move(grown);
  }
  coords.push_back(c);
  place(slots, c, static_cast<std::uint32_t>(coords.size()));
  return static_cast<std::uint32_t>(coords.size() - 1);
}

void SpatialGrid::CoordTable::reset() {
  coords.clear();
  slots.clear();
}

SpatialGrid::SpatialGrid(float cell_size)
    : cell_(cell_size > 0.0f && cell_size < 1e30f ? cell_size : 1.0f),
      inv_cell_(1.0 / static_cast<double>(cell_)) {}

bool SpatialGrid::coord_of(glm::vec3 p, glm::ivec3& c) const {
  for (int k = 0; k < 3; ++k) {
    const double v = std::floor(static_cast<double>(p[k]) * inv_cell_);
    if (!(v >= -kCoordLimit && v < kCoordLimit)) return false;  // also NaN
    c[k] = static_cast<int>(v);
  }
  return true;
}

std::uint32_t SpatialGrid::count_at(int level, glm::ivec3 c, std::uint32_t* cell_index) const {
  if (level == 0) {
    const std::uint32_t k = cell_table_.find(c);
    if (k == kNone) return 0;
    if (cell_index != nullptr) *cell_index = k;
    return static_cast<std::uint32_t>(cells_[k].entries.size());
  }
  const Level& l = levels_[level - 1];
  const std::uint32_t k = l.table.find(c);
  return k == kNone ? 0 : l.counts[k];
}

// Adds delta to the ancestors of vertex cell c on levels from_level..kLevels.
void SpatialGrid::add_counts(glm::ivec3 c, int from_level, int delta) {
  for (int level = from_level; level <= kLevels; ++level) {
    Level& l = levels_[level - 1];
    const std::uint32_t k = l.table.find_or_add(c >> level);
    if (k >= l.counts.size()) l.counts.resize(static_cast<std::size_t>(k) + 1, 0);
    l.counts[k] = static_cast<std::uint32_t>(static_cast<int>(l.counts[k]) + delta);
  }
}

void SpatialGrid::clear() {
  cell_table_.reset();
  cells_.clear();
  for (Level& l : levels_) {
    l.table.reset();
    l.counts.clear();
  }
  where_.clear();
  outliers_.clear();
  count_ = 0;
}

void SpatialGrid::insert(VertexId v, glm::vec3 p) {
  if (!v.is_valid() || v.idx == kOutlier) return;
  if (v.idx >= where_.size()) where_.resize(static_cast<std::size_t>(v.idx) + 1, kNone);
  glm::ivec3 c;
  const bool in_grid = coord_of(p, c);
  const std::uint32_t old = where_[v.idx];
  if (in_grid && old != kNone && old != kOutlier) {
    Cell& from = cells_[old];
    if (from.coord == c) {  // same cell: update in place
      for (std::uint32_t k = 0; k < from.entries.size(); ++k) {
        if (from.entries[k].id == v.idx) from.entries[k].p = p;
      }
      return;
    }
    // Move between cells: only the levels where the ancestors differ change.
    int level = 1;
    while (level <= kLevels && (from.coord >> level) != (c >> level)) ++level;
    const glm::ivec3 old_coord = from.coord;
    from.entries.erase_id(v.idx);
    for (int l = 1; l < level; ++l) {
      Level& lv = levels_[l - 1];
      --lv.counts[lv.table.find(old_coord >> l)];
      const std::uint32_t k = lv.table.find_or_add(c >> l);
      if (k >= lv.counts.size()) lv.counts.resize(static_cast<std::size_t>(k) + 1, 0);
      ++lv.counts[k];
    }
    const std::uint32_t to = cell_table_.find_or_add(c);
    if (to >= cells_.size()) cells_.push_back({c, {}});
    cells_[to].entries.push_back({p, v.idx});
    where_[v.idx] = to;
    return;
  }
  remove(v);
  ++count_;
  if (!in_grid) {
    outliers_.push_back({p, v.idx});
    where_[v.idx] = kOutlier;
    return;
  }
  // Empty cells stay (vertices tend to come back); clear() or rebuild() drops them.
  const std::uint32_t to = cell_table_.find_or_add(c);
  if (to >= cells_.size()) cells_.push_back({c, {}});
  cells_[to].entries.push_back({p, v.idx});
  where_[v.idx] = to;
  add_counts(c, 1, +1);
}

void SpatialGrid::remove(VertexId v) {
  if (!contains(v)) return;
  const std::uint32_t at = where_[v.idx];
  if (at == kOutlier) {
    for (std::size_t k = 0; k < outliers_.size(); ++k) {
      if (outliers_[k].id == v.idx) {
        outliers_[k] = outliers_.back();
        outliers_.pop_back();
        break;
      }
    }
  } else {
    cells_[at].entries.erase_id(v.idx);
  }
  if (at != kOutlier) add_counts(cells_[at].coord, 1, -1);
  where_[v.idx] = kNone;
  --count_;
}

void SpatialGrid::rebuild(const Mesh& mesh) {
  clear();
  for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i) {
    if (!mesh.is_deleted(VertexId(i))) insert(VertexId(i), mesh.position(VertexId(i)));
  }
}

void SpatialGrid::update(const Mesh& mesh, ChangeCursor& cursor) {
  const Changes ch = mesh.changes_since(cursor);
  if (ch.everything) {
    rebuild(mesh);
    return;
  }
  for (const VertexId v : ch.vertices) {
    if (mesh.is_live(v))
      insert(v, mesh.position(v));
    else
      remove(v);
  }
}

}  // namespace imc::mesh
