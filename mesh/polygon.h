// Triangulation of a simple polygon given by vertex indices (OBJ and PLY faces with
// more than three corners).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/error.h"

namespace imc::mesh {

// Ear clipping in the polygon's best-fit plane (Newell normal; the corners are
// projected onto the coordinate plane of its largest component, oriented so the
// polygon runs counter-clockwise). Deterministic: IEEE double arithmetic only, ears
// searched from the polygon's second corner on, so a convex polygon gives exactly the
// fan (0, k, k+1); a polygon that is not flat (a corner further than 1e-3 of its
// size from its plane) gets that fan too. Appends the triangles to `out`; an error
// (kind bad_value, no context) gives the reason, "degenerate (zero area)" (whether
// anything was appended then is not specified: callers fail the whole file).
base::Status triangulate_polygon(const std::vector<glm::vec3>& positions,
                                 std::vector<std::uint32_t> corners,
                                 std::vector<std::uint32_t>& out);

}  // namespace imc::mesh
