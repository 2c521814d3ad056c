#include "render/thumbnail.h"

#include "render/camera.h"

namespace imc::render {

std::string thumbnail_path(const std::string& mesh_path) {
  const std::string ext = ".ply";
  if (mesh_path.size() > ext.size() &&
      mesh_path.compare(mesh_path.size() - ext.size(), ext.size(), ext) == 0) {
    return mesh_path.substr(0, mesh_path.size() - ext.size()) + ".png";
  }
  return mesh_path + ".png";
}

base::Result<Image> render_thumbnail(Offscreen& offscreen, const SurfaceBuffers& mesh, glm::vec3 lo,
                                     glm::vec3 hi, int size) {
  const Framing framing = frame_box(lo, hi, 35.0f, 1.0f);
  FrameInput f;
  f.view_projection = framing.view_projection;
  f.eye = framing.eye;
  f.options.draw_environment = false;
  f.options.draw_shadows = false;
  f.mesh = &mesh;
  return offscreen.render(size, size, std::move(f));
}

}  // namespace imc::render
