// Quadric-error simplification that keeps vertex colours (imc-mesh simplify,
// docs/simplify.md). Edge collapses in order of a quadric error over position and
// colour, after Hoppe 1999 ("New quadric metric for simplifying meshes with
// appearance attributes"): the plane-distance quadric of Garland and Heckbert plus,
// per colour channel, the squared deviation from the face's linear colour field, so
// the geometric part is exactly the plain quadric (the `use_color = false` baseline)
// and the colour part is stored in 3 + 4x3 + 4 + 1 numbers per vertex instead of a
// full 7x7 matrix. Each collapse goes through mesh/operations' collapse_edge (link
// condition, degree, one-ring normals); sharp lines and borders only lose vertices by
// sliding along themselves, with constraint planes in the quadric. A function of the
// mesh and the options alone: a priority queue ordered by (cost, half-edge id), plain
// IEEE double arithmetic and sqrt. Single-threaded; not on the replicated path (the
// master or the command line runs it), but deterministic all the same.
#pragma once

#include <cstdint>

#include "base/error.h"
#include "mesh/mesh.h"

namespace imc::mesh {

struct SimplifyOptions {
  // Stop at this many faces or fewer: a collapse removes two faces (one on a border),
  // so a closed mesh ends at target_faces or target_faces - 1. In [1, face_count()].
  std::uint32_t target_faces = 0;
  // false: the plain geometric quadric; the merged vertex's colour is then
  // interpolated along the collapsed edge (the baseline colour QEM is compared to).
  bool use_color = true;
  // How much a colour difference weighs against a distance: a difference of 1 in one
  // channel costs as much as a distance of color_weight * (bounding-box diagonal).
  double color_weight = 0.02;
  // Weight of the planes through sharp and border edges (perpendicular to their
  // faces), relative to the face quadrics: a line may slide along itself freely but
  // bends at this price.
  double feature_weight = 100.0;
  // Every face of the one-ring keeps its normal within this cosine of the one it had
  // before the collapse (0.2: at most ~78 degrees per collapse; never a flip).
  float min_normal_cos = 0.2f;
  // And within this cosine of the normal its input face had (0.5: 60 degrees), which
  // bounds the sum of the turns: no face ends up on edge or turned over.
  float min_input_normal_cos = 0.5f;
};

struct SimplifyStats {
  std::uint32_t faces_before = 0;
  std::uint32_t faces_after = 0;
  std::uint32_t collapses = 0;
  std::uint32_t refused = 0;  // popped candidates collapse_edge or the rules turned down
  std::uint32_t passes = 0;   // queue rebuilds (1 when the first queue sufficed)
  bool target_reached = false;
  double max_cost = 0.0;  // largest quadric error of an applied collapse
};

// Simplifies `mesh` in place. Errors: target_faces 0 or above the face count
// ("simplify: target of 0 faces (must be at least 1)", "simplify: target of 900
// faces exceeds the mesh's 800"), a colour weight that is not finite and > 0, a
// negative or non-finite feature weight, min_normal_cos outside [-1, 1],
// min_input_normal_cos outside [0, 1]. When no further
// collapse is allowed before the target the mesh stays valid and the stats say
// target_reached = false.
base::Result<SimplifyStats> simplify(Mesh& mesh, const SimplifyOptions& options);

}  // namespace imc::mesh
