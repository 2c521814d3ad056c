// Pipes (thesis §2.4.1, §4.1.1): sketched tubes of circular cross-section that live in
// the Mesh as ordinary triangles. PipeSet is replicated Scene state (plain values,
// serialised field by field by the engine); pipe operations are deterministic
// functions of (PipeSet, Mesh, arguments) on the replicated path: circles from
// base::det::sincos, turn limits from base::det::cos, no libm.
//
// Geometry mapping: a pipe with centreline points c_0..c_n (front = index 0, back =
// index n) owns one ring of `sides` vertices per point, ring i at c_i perpendicular to
// the pipe, vertex j at angle 2*pi*j/sides from the ring's frame vector x towards
// cross(t, x) (t = direction of increasing index). Between rings i and i+1 lie 2*sides
// triangles (a_j, a_j+1, b_j+1), (a_j, b_j+1, b_j), outward-facing. Each end ring is
// closed by a fan around a cap vertex at the end point, so a pipe is a closed
// 2-manifold; PipeEnd keeps the end ring's ids (the cap is found from the mesh: the
// third vertex of the face on the ring's first edge, see end_cap). Extending an end deletes its cap
// (3 * sides half-edges, sides faces, the cap vertex, in fan order), adds the rings and
// caps the new end. Interior rings are not tracked (they are just mesh).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

// Replicated parameters of the pipe tool.
struct PipeParams {
  float segment_length_m = 0.05f;  // every new segment has this length
  float max_turn_rad = 0.35f;      // max angle between consecutive segments (~20 deg), in (0, pi/2]
  float end_snap_m = 0.1f;         // a stroke starting this close to an end extends it
  std::uint32_t min_sides = 6;     // ring vertex count: round(2 pi r / segment), clamped
  std::uint32_t max_sides = 64;
  std::uint32_t max_segments_per_step = 64;  // bound of one extend_pipe call, <= 4096
  bool operator==(const PipeParams&) const = default;
};

enum class PipeSide : std::uint8_t { front, back };

// One end: its ring's vertex ids in angle order and the frame vector x of that ring.
// Empty while the pipe has a single point.
struct PipeEnd {
  std::vector<VertexId> ring;
  glm::vec3 frame_x{0.0f};
  bool operator==(const PipeEnd&) const = default;
};

struct Pipe {
  std::vector<glm::vec3> centreline;  // front (0) to back
  float radius_m = 0.0f;
  glm::vec4 color{1.0f};
  std::uint32_t sides = 0;
  std::int32_t front_index = 0;  // index of centreline[0] since the pipe began (uv v)
  PipeEnd front, back;
  bool operator==(const Pipe&) const = default;
};

struct PipeSet {
  std::vector<Pipe> pipes;  // index = pipe id, never reordered
  bool operator==(const PipeSet&) const = default;
};

struct PipeEndRef {
  std::uint32_t pipe = 0;
  PipeSide side = PipeSide::back;
  bool operator==(const PipeEndRef&) const = default;
};

// The end nearest to `point` with distance <= threshold_m, or nullopt. Distances are
// compared exactly; ties go to the lower pipe index, then front before back. A pipe
// with one point offers that point as its back end only.
[[nodiscard]] std::optional<PipeEndRef> nearest_end(const PipeSet& set, glm::vec3 point,
                                                    float threshold_m);

// A new pipe of one point (no geometry yet); returns its back end. Errors name the
// argument ("pipe: radius_m must be finite and > 0, got 0").
base::Result<PipeEndRef> start_pipe(PipeSet& set, glm::vec3 point, float radius_m, glm::vec4 color,
                                    const PipeParams& params);
// What a stroke does at its first point: extend the nearest end within
// params.end_snap_m, else start a new pipe there.
base::Result<PipeEndRef> begin_stroke(PipeSet& set, glm::vec3 point, float radius_m,
                                      glm::vec4 color, const PipeParams& params);

// Grows the pipe at `end` towards `target`, segment by segment while the target is at
// least one segment length away (at most max_segments_per_step): each segment heads
// for the target but turns by at most max_turn_rad from the previous one, so bends
// stay smooth. Adds the rings and triangles to the mesh (colour = the pipe's) and
// returns the number of segments added (the mesh is untouched when 0). If the end's
// ring and cap are no longer intact (a tool or the tessellation changed them), the new
// part starts as a separate closed piece at the end point. Errors: bad pipe index,
// non-finite target or params.
base::Result<std::uint32_t> extend_pipe(PipeSet& set, Mesh& mesh, PipeEndRef end, glm::vec3 target,
                                        const PipeParams& params);

// The end's point and its outward unit direction (0 for a single-point pipe).
[[nodiscard]] glm::vec3 end_point(const Pipe& pipe, PipeSide side);
[[nodiscard]] glm::vec3 end_direction(const Pipe& pipe, PipeSide side);
// The cap vertex closing that end, or invalid when the end's ring and cap are not
// intact (then the next extension starts a separate piece).
[[nodiscard]] VertexId end_cap(const Mesh& mesh, const Pipe& pipe, PipeSide side);

}  // namespace imc::mesh
