// Writes the thumbnail of a mesh next to its saved file (thumbnail_path), for the
// gallery of saved meshes. Reads the mesh, owns nothing; needs the Offscreen's context.
// Not on the replicated path.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "mesh/mesh.h"
#include "render/offscreen.h"

namespace imc::render {

// The box around the live vertices ({0,0} box for an empty mesh).
struct Bounds {
  glm::vec3 lo{0.0f}, hi{0.0f};
  bool empty = true;
};
Bounds mesh_bounds(const mesh::Mesh& mesh);

// Renders and writes the PNG; errors name the file or the reason
// ("out/blob.ply: the mesh has no vertices, no thumbnail").
base::Status write_mesh_thumbnail(Offscreen& offscreen, const mesh::Mesh& mesh,
                                  const std::string& mesh_path, int size = 256);

}  // namespace imc::render
