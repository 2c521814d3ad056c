// Per-half-edge (corner) normals for smooth shading with creases (thesis §2.2.3):
// normal(h) is the normal of corner origin(h) in face(h). Around each vertex the fan
// is cut into wedges at sharp edges (and the border); every corner of a wedge gets the
// same normal, the normalised area-weighted sum of the wedge's face normals, so
// normals are shared across smooth edges and split across sharp ones.
// Normals are derived data (not state, not hashed) but computed deterministically.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

// Unnormalised face normal, cross(b - a, c - a): its length is twice the area.
[[nodiscard]] glm::vec3 face_area_normal(const Mesh& mesh, FaceId f);
// Unit face normal, or 0 for a degenerate face.
[[nodiscard]] glm::vec3 face_normal(const Mesh& mesh, FaceId f);

// True when the edge of interior half-edge h has a dihedral angle above the one whose
// cosine is cos_limit (the unit normals of its two faces satisfy dot < cos_limit).
// False on border edges and when either face is degenerate.
[[nodiscard]] bool exceeds_dihedral(const Mesh& mesh, HalfEdgeId h, float cos_limit);
// The same predicate on the two faces' unit normals (face_normal), for callers that
// compute each face's normal once.
[[nodiscard]] bool normals_exceed_dihedral(glm::vec3 a, glm::vec3 b, float cos_limit);
// Sets the sharp flag on the edges around `vertices` (every edge with an end in the
// list) whose dihedral angle exceeds angle_deg and clears it on the others; returns
// the number of those edges now sharp. For re-detecting creases after an edit; the
// whole-mesh detection on import is mesh/import.h detect_sharp_edges.
std::uint32_t mark_sharp_edges_around(Mesh& mesh, std::span<const VertexId> vertices,
                                      float angle_deg);

// Recomputes the corner normals of every half-edge leaving v (v's wedges).
void update_vertex_normals(Mesh& mesh, VertexId v);
// All corners of the mesh.
void compute_normals(Mesh& mesh);

// Incremental update: recomputes the corners of every live vertex whose normals may
// have changed since `cursor` (vertices the journal lists, the vertices of faces it
// lists, and their neighbours, whose face normals moved with them), or everything
// when the journal says so. Advances the cursor. Returns the vertices recomputed.
std::uint32_t update_normals(Mesh& mesh, ChangeCursor& cursor);

}  // namespace imc::mesh
