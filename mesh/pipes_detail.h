// Ring and cap building blocks of mesh/pipes.cpp that pipe editing (mesh/pipe_edit.cpp)
// shares: internal to imc_mesh, not an API. Deterministic like the rest of pipes.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "mesh/mesh.h"
#include "mesh/pipes.h"

namespace imc::mesh::pipe_detail {

// A unit vector perpendicular to unit t.
[[nodiscard]] glm::vec3 any_perpendicular(glm::vec3 t);
// x made perpendicular to unit t and unit length (any_perpendicular if x is along t).
[[nodiscard]] glm::vec3 transport(glm::vec3 x, glm::vec3 t);
// A ring of pipe.sides vertices around c in the plane of x and cross(t, x).
std::vector<VertexId> make_ring(Mesh& mesh, const Pipe& pipe, glm::vec3 c, glm::vec3 x, glm::vec3 t,
                                std::int32_t index, float segment_m);
// Closes a border ring with a fan around a new vertex at c, facing away from the pipe.
base::Result<VertexId> add_cap(Mesh& mesh, const Pipe& pipe, const std::vector<VertexId>& ring,
                               glm::vec3 c, PipeSide side);
// The cap of an end if it is still the ring and cap pipes.cpp made, else invalid.
[[nodiscard]] VertexId intact_cap(const Mesh& mesh, const PipeEnd& end, PipeSide side);
// Deletes an intact end's cap, leaving its ring a border loop.
void remove_cap(Mesh& mesh, const PipeEnd& end, VertexId cap, PipeSide side);

}  // namespace imc::mesh::pipe_detail
