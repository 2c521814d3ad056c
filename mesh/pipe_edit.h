// Pipe editing (thesis §2.4.1 "advanced features", §4.1.1): delete a pipe, cut it in
// two, shorten it from one end, change the radius of the whole pipe or of a range of
// its rings. Pure, deterministic functions of (PipeSet, Mesh, arguments) on the
// replicated path (DESIGN.md §4): the only arithmetic is +, -, *, / and sqrt (correctly
// rounded), elements are visited in ring order, never from an unordered container.
//
// A pipe's mesh is found from its end rings (mesh/pipes.h "Geometry mapping"): ring
// i + 1 is the third vertex of the faces on ring i's edges, walked from the front ring
// to the back one, with both caps intact. A pipe whose mesh is no longer that tube (a
// tessellating tool changed it, or a broken end continued as a separate piece) is
// refused by every edit except delete of a pipe without segments. Pipe ids never move:
// a deleted pipe stays in the PipeSet as an empty entry (no points, no rings), a cut
// appends the back part as a new pipe. Every edit leaves closed 2-manifold tubes.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "mesh/mesh.h"
#include "mesh/pipes.h"

namespace imc::mesh {

inline constexpr float kMaxPipeRadiusM = 1.0f;

// The rings of a pipe, ring i around centreline[i], each in angle order, and the two
// cap vertices. Errors: no such pipe, no segments, a mesh that is not the pipe's tube.
struct PipeRings {
  std::vector<std::vector<VertexId>> rings;
  VertexId front_cap, back_cap;
};
base::Result<PipeRings> pipe_rings(const PipeSet& set, const Mesh& mesh, std::uint32_t pipe);

// The pipe's triangles and vertices leave the mesh; the entry becomes Pipe{} (a pipe
// with no points: nearest_end and extend_pipe skip it). A pipe without segments has no
// mesh and just becomes empty. Errors: no such pipe, already deleted, broken mesh.
base::Status delete_pipe(PipeSet& set, Mesh& mesh, std::uint32_t pipe);

// Cuts out segment `segment` (between rings segment and segment + 1) and caps both
// sides: the pipe keeps points 0..segment, a new pipe (id = old pipe count, returned)
// gets the rest with the same radius, colour and sides. Both parts keep at least one
// segment: 1 <= segment <= segments - 2.
base::Result<std::uint32_t> cut_pipe(PipeSet& set, Mesh& mesh, std::uint32_t pipe,
                                     std::uint32_t segment);

// Removes `count` segments at `side` (their rings and the cap) and caps the new end;
// at least one segment stays: 1 <= count <= segments - 1.
base::Status shorten_pipe(PipeSet& set, Mesh& mesh, std::uint32_t pipe, PipeSide side,
                          std::uint32_t count);

// Moves the vertices of rings first..last (inclusive, 0 <= first <= last <= segments)
// to radius_m from their centreline point, along their present direction from it. The
// whole pipe (first 0, last = segments) also takes radius_m as the radius its
// extensions get. Sides and topology stay. radius_m in (0, kMaxPipeRadiusM].
base::Status set_pipe_radius(PipeSet& set, Mesh& mesh, std::uint32_t pipe, std::uint32_t first,
                             std::uint32_t last, float radius_m);

// The segment whose centreline is nearest to `point`, within threshold_m of it (plus
// the pipe's radius); ties go to the lower pipe, then the lower segment. For the tools.
struct PipeSegmentRef {
  std::uint32_t pipe = 0;
  std::uint32_t segment = 0;
  float distance_m = 0;  // point to the segment's centreline
  bool operator==(const PipeSegmentRef&) const = default;
};
[[nodiscard]] std::optional<PipeSegmentRef> nearest_segment(const PipeSet& set, glm::vec3 point,
                                                            float threshold_m);

// Number of segments (points - 1; 0 for an empty or single-point pipe).
[[nodiscard]] std::uint32_t segment_count(const Pipe& pipe);

}  // namespace imc::mesh
