#include "render/mesh_thumbnail.h"

#include "render/mesh_surface.h"
#include "render/thumbnail.h"

namespace imc::render {

Bounds mesh_bounds(const mesh::Mesh& m) {
  Bounds b;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const mesh::VertexId v(i);
    if (!m.is_live(v)) continue;
    const glm::vec3 p = m.position(v);
    b.lo = b.empty ? p : glm::min(b.lo, p);
    b.hi = b.empty ? p : glm::max(b.hi, p);
    b.empty = false;
  }
  return b;
}

base::Status write_mesh_thumbnail(Offscreen& offscreen, const mesh::Mesh& m,
                                  const std::string& mesh_path, int size) {
  const Bounds b = mesh_bounds(m);
  if (b.empty) {
    return base::Error{
        base::ErrorKind::invalid_argument, mesh_path, {}, "the mesh has no vertices, no thumbnail"};
  }
  offscreen.context().make_current();
  MeshSurface surface;
  SurfaceBuffers buffers;
  surface.sync(m, buffers);
  const auto image = render_thumbnail(offscreen, buffers, b.lo, b.hi, size);
  if (!image) return image.error();
  return write_png(image.value(), thumbnail_path(mesh_path));
}

}  // namespace imc::render
