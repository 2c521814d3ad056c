// Dynamic tessellation (thesis §3.5.4-3.5.5): keeps edge lengths near the preferred
// length L of the mesh's TessellationParams by edge split (> split_ratio L), collapse
// (< collapse_ratio L), valence-improving flips and tangential relaxation.
// tessellate() cleans up only the region of an edit; remesh() runs over the whole mesh
// (`imc-mesh remesh`). Deterministic: work lists sorted by a total order (length, then
// id), hard caps on passes and operations. Single-threaded; on the replicated path.
//
// Face-area criteria need no separate test: with every edge in [4/5 L, 4/3 L] a
// triangle's area and angles are bounded (a + b >= 8/5 L > c), so "area too large" is
// a long edge and a degenerate face always has an edge outside the band.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mesh/mesh.h"

namespace imc::mesh {

struct TessellationStats {
  std::uint32_t splits = 0;
  std::uint32_t collapses = 0;
  std::uint32_t flips = 0;
  std::uint32_t centres = 0;  // vertices moved by center_vertex
  std::uint32_t passes = 0;
  std::uint32_t projected = 0;  // vertex moves by the projection onto the input (remesh)
  bool capped = false;          // stopped by max_passes / max_operations before converging
  auto operator<=>(const TessellationStats&) const = default;
};

// What a clean-up did to a vertex, in the order it happened (for selections that must
// follow topology, e.g. a drag that spans several commands):
//   split:    `vertex` is new (it may reuse a freed slot), on the edge a-b;
//   collapse: `vertex` was removed, merged into a (b unused).
// Position-only changes (relaxation, the merged vertex moving) are not reported.
struct TessellationEvent {
  enum class Kind : std::uint8_t { split, collapse };
  Kind kind = Kind::split;
  VertexId vertex, a, b;
  bool operator==(const TessellationEvent&) const = default;
};

// Local clean-up after an edit that moved, added or recoloured `seeds`: processes the
// edges incident to the seeds and to every vertex the clean-up creates, for up to
// params().max_passes passes or params().max_operations topology edits. Cost scales
// with the region, never with the mesh. Relaxation touches only vertices whose
// connectivity changed, so the sculpted shape is kept.
// When `events` is given, the clean-up appends its TessellationEvents to it.
TessellationStats tessellate(Mesh& mesh, std::span<const VertexId> seeds,
                             std::vector<TessellationEvent>* events = nullptr);

class SurfaceProjector;

struct RemeshOptions {
  // After each round, move every non-border, non-sharp vertex to its closest point on
  // the input surface (as CGAL's isotropic_remeshing does), so relaxation and
  // collapse midpoints do not shrink or flatten the shape.
  bool project = true;
  // The surface to project onto; null: a copy of the mesh as remesh() finds it.
  const SurfaceProjector* surface = nullptr;
};

// Whole-mesh isotropic remeshing to edge length `edge_length` (also stored in the
// mesh's params): `iterations` rounds of split, collapse, flip and relaxation of all
// non-border, non-sharp vertices, then projection onto the input (see RemeshOptions).
// Border and sharp edges are split but never collapsed or flipped. Not on the
// replicated path (`imc-mesh remesh`, benchmarks); deterministic all the same.
TessellationStats remesh(Mesh& mesh, float edge_length, std::uint32_t iterations,
                         const RemeshOptions& options = {});

// Share of live edges with length in [lo L, hi L] (for reports and tests).
[[nodiscard]] double edge_length_share(const Mesh& mesh, float lo, float hi);

}  // namespace imc::mesh
