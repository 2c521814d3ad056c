// Mesh::from_triangles: batch construction from an indexed triangle list (see mesh.h).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/edge_groups.h"
#include "mesh/mesh.h"

namespace imc::mesh {

namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{a} << 32) | b;
}

// Each edge's half-edges: two of opposite directions are mates, one is a border; a
// direction used twice is a non-manifold edge or an inconsistent orientation, reported
// for the smallest such (origin, target) with its two lowest half-edges. Returns the
// mate of every corner (kInvalid on a border).
base::Result<std::vector<std::uint32_t>> pair_mates(std::span<const std::uint32_t> indices,
                                                    std::uint32_t nv) {
  const EdgeGroups groups = group_edges(indices, nv);
  std::vector<std::uint32_t> mate(indices.size(), Id<HalfEdgeTag>::kInvalid);
  std::uint64_t worst = ~std::uint64_t{0};  // the smallest duplicated (origin << 32 | target)
  std::uint32_t worst_h[2] = {0, 0};
  const auto origin_target = [&](std::uint32_t h) {
    return edge_key(indices[h], corner_target(indices, h));
  };
  for (std::uint32_t e = 0; e < groups.edge_count(); ++e) {
    const std::uint32_t* c = groups.corners.data() + groups.first[e];
    const std::uint32_t n = groups.first[e + 1] - groups.first[e];
    if (n == 2 && origin_target(c[0]) != origin_target(c[1])) {
      mate[c[0]] = c[1];
      mate[c[1]] = c[0];
      continue;
    }
    // The two lowest half-edges of each direction (the group is in corner order).
    std::uint32_t used[2][2] = {{0, 0}, {0, 0}}, uses[2] = {0, 0};
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t d = indices[c[i]] < corner_target(indices, c[i]) ? 0 : 1;
      if (uses[d] < 2) used[d][uses[d]] = c[i];
      ++uses[d];
    }
    for (std::uint32_t d = 0; d < 2; ++d) {
      const std::uint64_t key = origin_target(used[d][0]);
      if (uses[d] < 2 || key >= worst) continue;
      worst = key;
      worst_h[0] = used[d][0];
      worst_h[1] = used[d][1];
    }
  }
  if (worst != ~std::uint64_t{0}) {
    return base::Error{
        base::ErrorKind::bad_structure,
        "from_triangles",
        {},
        "edge " + std::to_string(worst >> 32) + "->" + std::to_string(worst & 0xFFFFFFFFu) +
            " is used by triangles " + std::to_string(worst_h[0] / 3) + " and " +
            std::to_string(worst_h[1] / 3) + " (non-manifold edge or inconsistent orientation)"};
  }
  return mate;
}

}  // namespace

base::Result<Mesh> Mesh::from_triangles(std::span<const glm::vec3> positions,
                                        std::span<const std::uint32_t> indices,
                                        const TessellationParams& params) {
  using base::ErrorKind;
  auto fail = [](ErrorKind kind, std::string why) {
    return base::Error{kind, "from_triangles", {}, std::move(why)};
  };
  if (indices.size() % 3 != 0) {
    return fail(ErrorKind::invalid_argument,
                "index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  }
  if (positions.size() >= Id<VertexTag>::kInvalid || indices.size() >= Id<HalfEdgeTag>::kInvalid) {
    return fail(ErrorKind::over_limit, "too many elements");
  }
  const std::uint32_t nv = static_cast<std::uint32_t>(positions.size());
  const std::uint32_t nf = static_cast<std::uint32_t>(indices.size() / 3);
  for (std::uint32_t f = 0; f < nf; ++f) {
    const std::uint32_t a = indices[3 * f], b = indices[3 * f + 1], c = indices[3 * f + 2];
    for (std::uint32_t i : {a, b, c}) {
      if (i >= nv) {
        return fail(ErrorKind::invalid_argument,
                    "triangle " + std::to_string(f) + ": vertex index " + std::to_string(i) +
                        " out of range (" + std::to_string(nv) + " vertices)");
      }
    }
    if (a == b || b == c || c == a) {
      return fail(ErrorKind::invalid_argument,
                  "triangle " + std::to_string(f) + " repeats a vertex (" + std::to_string(a) +
                      ", " + std::to_string(b) + ", " + std::to_string(c) + ")");
    }
  }

  base::Result<std::vector<std::uint32_t>> paired = pair_mates(indices, nv);
  if (!paired) return std::move(paired).error();
  const std::vector<std::uint32_t>& mate = *paired;

  Mesh m;
  m.params_ = params;
  m.vertices_.resize(nv);
  for (std::uint32_t i = 0; i < nv; ++i) m.vertices_[i].position = positions[i];
  m.faces_.resize(nf);
  m.halfedges_.resize(indices.size());
  m.normals_.assign(indices.size(), glm::vec3(0.0f));
  for (std::uint32_t f = 0; f < nf; ++f) {
    m.faces_[f].halfedge = HalfEdgeId(3 * f);
    for (std::uint32_t k = 0; k < 3; ++k) {
      HalfEdgeRec& r = m.halfedges_[3 * f + k];
      r.origin = VertexId(indices[3 * f + k]);
      r.next = HalfEdgeId(3 * f + (k + 1) % 3);
      r.prev = HalfEdgeId(3 * f + (k + 2) % 3);
      r.face = FaceId(f);
      r.mate = HalfEdgeId(mate[3 * f + k]);
    }
  }
  // Any outgoing half-edge per vertex, then the border one, then count the fan.
  std::vector<std::uint32_t> out_count(nv, 0);
  for (std::uint32_t h = 0; h < indices.size(); ++h) {
    const std::uint32_t v = indices[h];
    ++out_count[v];
    if (!m.vertices_[v].out.is_valid()) m.vertices_[v].out = HalfEdgeId(h);
  }
  // Walked on the local mate array (next and prev are within the triangle here): from
  // the first half-edge forward to the border one, then back from the start; a fan that
  // does not hold all of the vertex's half-edges is a non-manifold vertex.
  const auto next_of = [](std::uint32_t h) { return h - h % 3 + (h % 3 + 1) % 3; };
  const auto prev_of = [](std::uint32_t h) { return h - h % 3 + (h % 3 + 2) % 3; };
  constexpr std::uint32_t kNone = Id<HalfEdgeTag>::kInvalid;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (out_count[v] == 0) continue;
    const std::uint32_t start = m.vertices_[v].out.idx;
    std::uint32_t h = start;
    std::uint32_t fan = 1;
    bool border = false;
    for (; fan <= out_count[v]; ++fan) {
      if (mate[h] == kNone) {
        border = true;
        break;
      }
      if (next_of(mate[h]) == start) break;
      h = next_of(mate[h]);
    }
    if (border) {
      m.vertices_[v].out = HalfEdgeId(h);
      for (std::uint32_t back = start; fan <= out_count[v] && mate[prev_of(back)] != kNone; ++fan)
        back = mate[prev_of(back)];
    }
    if (fan != out_count[v]) {
      return fail(ErrorKind::bad_structure, "vertex " + std::to_string(v) + " is non-manifold (" +
                                                std::to_string(out_count[v]) + " faces, " +
                                                std::to_string(fan) + " in one fan)");
    }
  }
  m.hash_cache_ = HashCache{};
  m.revision_ = 1;
  return m;
}

}  // namespace imc::mesh
