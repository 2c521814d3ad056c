// Mesh thumbnails: a square three-quarter view of the mesh alone (no environment, no
// cursor) on the renderer's dark background, written as a PNG next to each saved PLY
// and shown in the gallery. Needs an Offscreen (its GL context); one thread.
// Not on the replicated path.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "render/offscreen.h"
#include "render/surface_buffers.h"

namespace imc::render {

// "out/blob.ply" -> "out/blob.png"; any other name gets ".png" appended.
std::string thumbnail_path(const std::string& mesh_path);

// The buffers' mesh framed by its bounding box [lo, hi], size x size pixels.
base::Result<Image> render_thumbnail(Offscreen& offscreen, const SurfaceBuffers& mesh, glm::vec3 lo,
                                     glm::vec3 hi, int size = 256);

}  // namespace imc::render
