// Shadow mapping (optional, RenderOptions::shadow_mapping): the mesh's depth seen from
// the directional light, so its shadow falls on everything lit (floor, shelves, the
// mesh itself), not only on the floor plane like the projected shadow. Owns a depth
// texture + framebuffer; needs its GL context current. Not on the replicated path.
#pragma once

#include <glm/glm.hpp>

namespace imc::render {

class ShadowMap {
 public:
  explicit ShadowMap(int size = 1024);
  ~ShadowMap();
  ShadowMap(const ShadowMap&) = delete;
  ShadowMap& operator=(const ShadowMap&) = delete;

  // An orthographic view along -light covering the room (about 6 m across, 15 m deep).
  static glm::mat4 light_view_projection(glm::vec3 light_dir);

  // Binds the depth target (clears it, sets the viewport); end() restores the
  // framebuffer and viewport that were bound before begin().
  void begin();
  void end();
  void bind_texture(int unit) const;
  int size() const { return size_; }

 private:
  int size_ = 0;
  unsigned fbo_ = 0, depth_ = 0;
  int saved_fbo_ = 0;
  int saved_viewport_[4] = {0, 0, 0, 0};
};

}  // namespace imc::render
