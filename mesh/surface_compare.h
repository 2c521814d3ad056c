// How far apart two triangle surfaces are, in shape and in colour (for imc-mesh
// simplify's report, its tests and bench/mesh_simplify_bench.cpp): a sampled
// symmetric Hausdorff distance and the colour difference at sample points. Samples
// are every live vertex plus points drawn area-proportionally on the faces with a
// fixed xorshift generator, so the figures are a function of the two meshes and the
// arguments. Exact closest points through mesh/surface_projector. Double arithmetic;
// single-threaded; not on the replicated path.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mesh/mesh.h"

namespace imc::mesh {

struct SurfaceComparison {
  // Sampled symmetric Hausdorff distance: the largest distance from a sample on
  // either surface to the other surface (mesh units), and as a share of the
  // reference's bounding-box diagonal.
  double hausdorff = 0.0;
  double hausdorff_of_diagonal = 0.0;
  double mean_distance = 0.0;  // mean over the samples of both directions
  // Colour: at each sample of the reference, its interpolated RGB against the other
  // surface's interpolated RGB at the closest point; the Euclidean RGB difference
  // (channels in [0, 1], so at most sqrt 3). Alpha is not compared.
  double color_rms = 0.0;
  double color_max = 0.0;
  std::size_t samples = 0;  // samples on the reference (the other has as many faces drawn)
};

// `face_samples` points drawn on each surface in addition to its vertices.
SurfaceComparison compare_surfaces(const Mesh& reference, const Mesh& other,
                                   std::uint32_t face_samples, std::uint64_t seed = 1);

}  // namespace imc::mesh
