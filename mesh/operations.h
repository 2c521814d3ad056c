// Local topology operations on the half-edge mesh: edge split, edge collapse, edge
// flip and center_vertex (tangential relaxation). Each is a deterministic function of
// (mesh, arguments): plain float arithmetic (+ - * / sqrt), no containers iterated in
// unspecified order. Single-threaded; on the replicated path. Each operation either
// applies completely, leaving validate() clean, or changes nothing and says why.
#pragma once

#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

#include "mesh/mesh.h"

namespace imc::mesh {

enum class OpStatus : std::uint8_t {
  ok,
  not_live,        // the id names no live element
  border,          // a border edge or vertex is protected
  sharp,           // a sharp edge or vertex is protected
  link_condition,  // collapse would make the surface non-manifold
  degenerate,      // result would have a vertex of too low degree or a zero-area face
  fold_over,       // a face would turn over (or rotate more than allowed)
  too_long,        // collapse would create an edge above the allowed length
  edge_exists,     // flip target edge already exists
};
[[nodiscard]] const char* describe(OpStatus s);

// Splits the edge of h at origin + t (target - origin). Both neighbouring faces are
// cut in two; the new vertex interpolates colour and uv; the halves keep the edge's
// sharp flag. Returns the new vertex (never fails on a live half-edge).
VertexId split_edge(Mesh& mesh, HalfEdgeId h, float t = 0.5f);

struct CollapseOptions {
  bool allow_border = false;  // collapse a border edge (along the border)
  bool allow_sharp = false;   // collapse a sharp edge (along the sharp line)
  // Collapse a sharp edge only to slide origin(h) along its sharp line: origin(h) has
  // exactly two sharp edges, h one of them (the line's ends and crossings stay).
  // Independent of allow_sharp, which refuses such a vertex (mesh/simplify uses this).
  bool slide_sharp = false;
  // Every face around the merged vertex keeps its normal within this cosine of the
  // old one (0.5 = at most 60 degrees); zero-area results are always refused.
  float min_normal_cos = 0.5f;
  // Refuse when an edge at the merged vertex would be longer than this.
  float max_edge_length = std::numeric_limits<float>::infinity();
};
// Removes origin(h) by merging it into target(h), which moves to `position`.
// Protected: origin(h) on a border, or on a sharp edge, unless the edge itself is a
// border / sharp edge and the matching allow_* option is set; and target(h) on a
// border/sharp edge may only stay where it is (position == its position).
[[nodiscard]] OpStatus can_collapse(const Mesh& mesh, HalfEdgeId h, glm::vec3 position,
                                    const CollapseOptions& options = {});
// Returns ok and the surviving vertex is target(h), or the refusal (mesh unchanged).
OpStatus collapse_edge(Mesh& mesh, HalfEdgeId h, glm::vec3 position,
                       const CollapseOptions& options = {});

// Replaces the edge of h (a-b, faces (a,b,c) and (b,a,d)) by c-d. Refused on border
// and sharp edges, when c-d exists, when a or b would drop below degree 3 (2 on a
// border), or when a new face would turn over (normals of the two new faces must
// agree with each other and with the old ones by min_normal_cos).
[[nodiscard]] OpStatus can_flip(const Mesh& mesh, HalfEdgeId h, float min_normal_cos = 0.0f);
OpStatus flip_edge(Mesh& mesh, HalfEdgeId h, float min_normal_cos = 0.0f);
// Valence criterion: sum of squared deviations of the four vertices from their
// ideal degree (6 inside, 4 on a border) strictly decreases by flipping.
[[nodiscard]] bool flip_improves_valence(const Mesh& mesh, HalfEdgeId h);
// Delaunay criterion: the two angles opposite the edge sum to more than pi
// (cot alpha + cot beta < 0), so flipping makes the pair Delaunay.
[[nodiscard]] bool flip_improves_delaunay(const Mesh& mesh, HalfEdgeId h);

// Moves v by `weight` of the way to the centroid of its neighbours, projected into
// the tangent plane (area-weighted vertex normal). Refused on border vertices, on
// vertices with a sharp edge, and when a face would turn over.
OpStatus center_vertex(Mesh& mesh, VertexId v, float weight);

// Helpers shared with the tessellation.
[[nodiscard]] bool is_feature(const Mesh& mesh, VertexId v);          // border or sharp edge
[[nodiscard]] glm::vec3 vertex_normal(const Mesh& mesh, VertexId v);  // area-weighted, unit or 0
[[nodiscard]] float edge_length(const Mesh& mesh, HalfEdgeId h);

}  // namespace imc::mesh
