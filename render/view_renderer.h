// Draws one view (one screen, one eye) into the bound framebuffer: the outdoor
// backdrop, floor, shelves and tools, info screen, the mesh with its projected shadow,
// the cursor disk, debug edges and vertices, and caller overlays. Owns its programs,
// textures and environment buffers; one instance per GL context, used from that
// context's thread. Not on the replicated path.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/error.h"
#include "render/environment.h"
#include "render/geometry.h"
#include "render/off_axis.h"
#include "render/surface_buffers.h"
#include "render/view_state.h"

namespace imc::render {

class GlProgram;
class GlTexture;
class ShadowMap;

// Extra geometry drawn after the scene (test bars, simulator markers).
struct Overlay {
  const GpuBatch* batch = nullptr;
  glm::mat4 model{1.0f};
  glm::vec4 color{1.0f};  // multiplies the vertex colours
  bool lit = false;
};

// Scene mode: an object besides the active one (render/view_state.h's ViewState has the
// active one's cursor; these draw without it).
struct ObjectDraw {
  const SurfaceBuffers* mesh = nullptr;
  glm::mat4 model{1.0f};
  bool multi_texture = false;  // a landscape (and the config allows blending)
};

struct FrameInput {
  ViewProjection view_projection;
  glm::vec3 eye{0.0f};
  ViewState view;
  RenderOptions options;
  const SurfaceBuffers* mesh = nullptr;  // may be null
  glm::mat4 mesh_model{1.0f};
  std::vector<ObjectDraw> objects;  // the scene's other objects
  std::vector<Overlay> overlays;
};

class ViewRenderer {
 public:
  // Errors: a shader compiler log naming the program (GlProgram::build).
  static base::Result<std::unique_ptr<ViewRenderer>> create(const EnvironmentLayout& layout = {});
  ~ViewRenderer();
  ViewRenderer(const ViewRenderer&) = delete;
  ViewRenderer& operator=(const ViewRenderer&) = delete;

  void set_tools(const ToolShelfState& shelf);
  void set_info_screen(const InfoScreenState& info);
  void set_gallery(const GalleryState& gallery);
  const EnvironmentLayout& layout() const { return layout_; }
  // Unit vector towards the (directional) light; shadows fall along its opposite.
  glm::vec3 light_direction() const { return light_dir_; }

  void draw(const FrameInput& frame);

 private:
  ViewRenderer();
  void draw_environment(const FrameInput& f);
  void draw_mesh(const FrameInput& f);
  void draw_shadow(const FrameInput& f);
  void draw_shadow_map(const FrameInput& f);
  void set_lighting(GlProgram& p);  // shadow-map uniforms of the lit program
  void draw_cursor_ring(const FrameInput& f);
  void draw_lit(const GpuBatch& batch, const FrameInput& f, const GlTexture* detail,
                float uv_scale);

  EnvironmentLayout layout_;
  glm::vec3 light_dir_;
  std::unique_ptr<GlProgram> lit_, simple_, unlit_, sky_;
  std::unique_ptr<GlTexture> detail_, sand_, grass_, rock_, snow_, floor_tex_, info_image_;
  std::unique_ptr<GpuBatch> sky_box_, ground_, floor_, shelves_, tools_, info_panel_, info_text_,
      info_quad_, ring_, gallery_frames_;
  std::vector<std::unique_ptr<GpuBatch>> gallery_pictures_;
  std::vector<std::unique_ptr<GlTexture>> gallery_textures_;
  std::unique_ptr<ShadowMap> shadow_map_;
  bool shadow_on_ = false;  // this frame samples the shadow map
};

// The planar projection onto y = height along -light (light.y > 0).
glm::mat4 shadow_matrix(glm::vec3 light_dir, float height);

}  // namespace imc::render
