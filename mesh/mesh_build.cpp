// Mesh::from_triangles: batch construction from an indexed triangle list (see mesh.h).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace imc::mesh {

namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{a} << 32) | b;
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

  // Directed edges sorted by (origin, target): duplicates are non-manifold or flipped.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;
  edges.reserve(indices.size());
  for (std::uint32_t h = 0; h < indices.size(); ++h) {
    const std::uint32_t f = h / 3, k = h % 3;
    edges.emplace_back(edge_key(indices[h], indices[3 * f + (k + 1) % 3]), h);
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (edges[i].first == edges[i - 1].first) {
      return fail(ErrorKind::bad_structure, "edge " + std::to_string(edges[i].first >> 32) + "->" +
                                                std::to_string(edges[i].first & 0xFFFFFFFFu) +
                                                " is used by triangles " +
                                                std::to_string(edges[i - 1].second / 3) + " and " +
                                                std::to_string(edges[i].second / 3) +
                                                " (non-manifold edge or inconsistent orientation)");
    }
  }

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
    }
  }
  for (const auto& [key, h] : edges) {
    const std::uint64_t twin = (key << 32) | (key >> 32);
    auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(twin, std::uint32_t{0}));
    if (it != edges.end() && it->first == twin) m.halfedges_[h].mate = HalfEdgeId(it->second);
  }
  // Any outgoing half-edge per vertex, then the border one, then count the fan.
  std::vector<std::uint32_t> out_count(nv, 0);
  for (std::uint32_t h = 0; h < indices.size(); ++h) {
    const std::uint32_t v = indices[h];
    ++out_count[v];
    if (!m.vertices_[v].out.is_valid()) m.vertices_[v].out = HalfEdgeId(h);
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (out_count[v] == 0) continue;
    HalfEdgeId h = m.vertices_[v].out;
    const HalfEdgeId start = h;
    for (std::uint32_t guard = 0; guard < out_count[v]; ++guard) {
      const HalfEdgeId mt = m.mate(h);
      if (!mt.is_valid() || m.next(mt) == start) break;
      h = m.next(mt);
    }
    if (m.is_border(h)) m.vertices_[v].out = h;
    std::uint32_t fan = 0;
    m.for_each_outgoing(VertexId(v), [&](HalfEdgeId) { ++fan; });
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
