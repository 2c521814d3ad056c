// The modelling operations the tools apply (thesis §2.4.2, §2.4.3, §4.1): drag a
// selection with a Gaussian falloff, sculpt along the normal, raise or drag a
// landscape along +y, and paint colour (= four texture-blend weights, sand, grass,
// rock, snow; thesis §3.5.6). Each is a deterministic function of (mesh, selection,
// arguments) on the replicated path: falloff from base::det::gaussian_falloff, work in id
// order, no unordered iteration. The local tessellation after an edit is a seam
// (LocalTessellation) so mesh/remesh can be plugged in; it reports what it did to
// vertices (VertexEvent) and a DragSelection follows those events.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

// How a tool measures the distance from the picked vertex (at selection time).
enum class DistanceMetric : std::uint8_t {
  euclidean,   // 3D distance (blob tools, paint)
  horizontal,  // distance in the xz plane (landscape tools: heightmap-like, thesis §2.4.3)
};

// A drag's selection: replicated Scene state, kept from selection until the drag
// ends. All vectors are parallel and sorted by vertex id; plain values, so the engine
// serialises them field by field. `displacement` is the total displacement applied so
// far; every step sets position = start + gaussian_falloff(distance, radius) *
// displacement, so a drag is a pure function of its total displacement and never
// accumulates error.
struct DragSelection {
  VertexId centre;        // the picked vertex
  float radius_m = 0.0f;  // selection radius (hard limit of the falloff)
  DistanceMetric metric = DistanceMetric::euclidean;
  glm::vec3 displacement{0.0f};    // total displacement of the last step
  std::vector<VertexId> vertices;  // ascending
  std::vector<float> distances;    // distance to centre at selection time
  std::vector<glm::vec3> start;    // positions at selection time
  bool operator==(const DragSelection&) const = default;
};

// What a local tessellation did to a vertex, reported in the order it happened.
//   split:    `vertex` is new, on the edge a-b (it may reuse a freed slot);
//   collapse: `vertex` was removed, merged into a (b unused).
// Position-only changes (relaxation) are not reported.
struct VertexEvent {
  enum class Kind : std::uint8_t { split, collapse };
  Kind kind = Kind::split;
  VertexId vertex, a, b;
  bool operator==(const VertexEvent&) const = default;
};

// The dynamic tessellation a tool runs once after moving vertices (DESIGN.md §4 rule 4:
// inside the same command): processes the faces around `region` (ascending ids) and
// appends its VertexEvents. An empty std::function means "no clean-up".
using LocalTessellation = std::function<void(Mesh& mesh, std::span<const VertexId> region,
                                             std::vector<VertexEvent>& events)>;

struct ToolStats {
  std::uint32_t selected = 0;  // vertices in the selection
  std::uint32_t moved = 0;     // vertices whose position (or colour) changed
  std::uint32_t events = 0;    // VertexEvents the tessellation reported
  bool operator==(const ToolStats&) const = default;
};

// Live vertices connected to `centre` through edges whose both ends lie within
// radius_m of it (strictly less), by breadth-first search; ascending ids, with the
// distances. The work is bounded by the size of that region, not of the mesh.
struct Selection {
  std::vector<VertexId> vertices;
  std::vector<float> distances;
};
[[nodiscard]] base::Result<Selection> select_region(const Mesh& mesh, VertexId centre,
                                                    float radius_m, DistanceMetric metric);

// Starts a drag: the selection at the current positions, displacement 0. Errors:
// "drag: vertex 12 is not live", "drag: radius_m must be finite and > 0, got 0".
[[nodiscard]] base::Result<DragSelection> select_for_drag(
    const Mesh& mesh, VertexId centre, float radius_m,
    DistanceMetric metric = DistanceMetric::euclidean);

// One drag step to the total `displacement`, then the tessellation over the selection,
// then follow_topology on its events. Vertices of the selection no longer live are
// skipped. Error (nothing changed) on a non-finite displacement.
base::Result<ToolStats> drag_to(Mesh& mesh, DragSelection& selection, glm::vec3 displacement,
                                const LocalTessellation& tessellate = {});
// Landscape grab-and-drag: drag_to with displacement (0, height_m, 0).
base::Result<ToolStats> drag_landscape_to(Mesh& mesh, DragSelection& selection, float height_m,
                                          const LocalTessellation& tessellate = {});

// Keeps a selection valid across topology edits (`displacement` unchanged). Events
// are taken in order; positions are read after all of them (p below):
//   split:    the new vertex joins when a or b is selected; its distance is the mean
//             of the selected ends' distances, and its start is chosen so that the
//             current step maps it to where it is now (start = p - w(d) * displacement),
//             so the surface never jumps;
//   collapse: the removed vertex drops out; if a is selected it is re-based the same
//             way, since the collapse moved it (re-basing instead of snapping back
//             keeps the clean-up from undoing itself on the next step). Exception:
//             the picked vertex's entry (distance 0) is never re-based; if the picked
//             vertex is removed, a takes over that entry. So the picked point follows
//             start + displacement exactly (the next step puts it back on that path).
// Vertices never touched by an event keep their entries bit for bit, so a drag without
// topology changes returns exactly to the start positions at displacement 0.
void follow_topology(DragSelection& selection, const Mesh& mesh,
                     std::span<const VertexEvent> events);

// The per-step clean-up of a drag, reporting VertexEvents: splits edges longer than
// split_ratio L (longest first) and collapses edges shorter than collapse_ratio L
// (shortest first, never creating an edge above split_ratio L; border and sharp
// edges kept) around the region and the vertices it creates, within the mesh's
// max_passes and at most min(max_operations, 2 * region size + 16) edits, so one step
// costs in proportion to its region. No flips and no relaxation, so vertices it does not
// split or merge stay where the drag put them. Run mesh/remesh.h tessellate() over the
// selection when the drag ends for flips and relaxation.
[[nodiscard]] LocalTessellation drag_step_cleanup();

// mesh/remesh.h tessellate() (split, collapse, flip, relaxation) as a
// LocalTessellation, its TessellationEvents passed on as VertexEvents. The clean-up
// for sculpt and landscape raise; a drag may use it too (vertices it relaxes without
// an event are put back on their paths by the next step).
[[nodiscard]] LocalTessellation region_tessellation();

// Sculpt step: selects again around `centre` (the selection follows the tool), then
// moves each selected vertex by gaussian_falloff(d, r) * amount_m along its
// area-weighted vertex normal (all normals taken before anything moves); amount_m > 0
// pushes outwards, < 0 pulls in. Then the tessellation over the moved vertices.
base::Result<ToolStats> sculpt(Mesh& mesh, VertexId centre, float radius_m, float amount_m,
                               const LocalTessellation& tessellate = {});

// Continuous landscape raise (amount_m > 0) or lower (< 0): like sculpt, but along +y
// only and with horizontal distances.
base::Result<ToolStats> raise_landscape(Mesh& mesh, VertexId centre, float radius_m, float amount_m,
                                        const LocalTessellation& tessellate = {});

// Paint: colour += (rgba - colour) * strength * gaussian_falloff(d, r) per channel,
// clamped to [0, 1], over the euclidean selection. strength in [0, 1]. Geometry is
// untouched, so there is no tessellation.
base::Result<ToolStats> paint(Mesh& mesh, VertexId centre, float radius_m, glm::vec4 rgba,
                              float strength);

}  // namespace imc::mesh
