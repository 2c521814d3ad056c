// SpatialGrid storage: cells in a vector, an open-addressing table from cell
// coordinates to cells, and each vertex's cell for O(cell size) removal.
#include "mesh/spatial_grid.h"

#include <algorithm>

namespace imc::mesh {
namespace {

constexpr int kCoordLimit = 1 << 20;  // cells beyond +-2^20 are clamped to the edge

std::uint64_t hash_coord(glm::ivec3 c) {
  const auto x = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x + kCoordLimit));
  const auto y = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y + kCoordLimit));
  const auto z = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z + kCoordLimit));
  const std::uint64_t key = (x << 42) | (y << 21) | z;
  return key * 0x9E3779B97F4A7C15ull;
}

}  // namespace

SpatialGrid::SpatialGrid(float cell_size)
    : cell_(cell_size > 0.0f && cell_size < 1e30f ? cell_size : 1.0f), inv_cell_(1.0 / static_cast<double>(cell_)) {
  table_.assign(64, 0);
}

glm::ivec3 SpatialGrid::coord_of(glm::dvec3 p) const {
  auto axis = [&](double v) {
    const double c = std::floor(v * inv_cell_);
    if (!(c > -kCoordLimit)) return -kCoordLimit;  // also NaN
    if (c > kCoordLimit - 1) return kCoordLimit - 1;
    return static_cast<int>(c);
  };
  return {axis(p.x), axis(p.y), axis(p.z)};
}

std::uint32_t SpatialGrid::find_cell(glm::ivec3 c) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t i = hash_coord(c) >> 32 & mask;; i = (i + 1) & mask) {
    const std::uint32_t slot = table_[i];
    if (slot == 0) return kNone;
    if (cells_[slot - 1].coord == c) return slot - 1;
  }
}

void SpatialGrid::grow_table() {
  std::vector<std::uint32_t> t(table_.size() * 2, 0);
  const std::size_t mask = t.size() - 1;
  for (std::uint32_t k = 0; k < cells_.size(); ++k) {
    std::size_t i = hash_coord(cells_[k].coord) >> 32 & mask;
    while (t[i] != 0) i = (i + 1) & mask;
    t[i] = k + 1;
  }
  table_ = std::move(t);
}

std::uint32_t SpatialGrid::find_or_add_cell(glm::ivec3 c) {
  const std::uint32_t found = find_cell(c);
  if (found != kNone) return found;
  if ((cells_.size() + 1) * 2 > table_.size()) grow_table();
  const std::size_t mask = table_.size() - 1;
  std::size_t i = hash_coord(c) >> 32 & mask;
  while (table_[i] != 0) i = (i + 1) & mask;
  cells_.push_back({c, {}});
  table_[i] = static_cast<std::uint32_t>(cells_.size());
  return static_cast<std::uint32_t>(cells_.size() - 1);
}

void SpatialGrid::clear() {
  cells_.clear();
  table_.assign(64, 0);
  where_.clear();
  count_ = 0;
}

void SpatialGrid::insert(VertexId v, glm::vec3 p) {
  if (!v.is_valid()) return;
  const glm::ivec3 c = coord_of(glm::dvec3(p));
  if (v.idx >= where_.size()) where_.resize(static_cast<std::size_t>(v.idx) + 1, kNone);
  const std::uint32_t old = where_[v.idx];
  if (old != kNone && cells_[old].coord == c) {
    for (Entry& e : cells_[old].entries) {
      if (e.id == v.idx) e.p = p;
    }
    return;
  }
  remove(v);
  // Empty cells stay (vertices tend to come back); a rebuild drops them.
  const std::uint32_t k = find_or_add_cell(c);
  cells_[k].entries.push_back({p, v.idx});
  where_[v.idx] = k;
  ++count_;
}

void SpatialGrid::remove(VertexId v) {
  if (!contains(v)) return;
  std::vector<Entry>& entries = cells_[where_[v.idx]].entries;
  const auto it = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.id == v.idx; });
  *it = entries.back();  // order inside a cell is irrelevant: ties break on id
  entries.pop_back();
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
    if (mesh.is_live(v)) insert(v, mesh.position(v));
    else remove(v);
  }
}

}  // namespace imc::mesh
