// An offscreen render target: RGBA8 colour and depth24/stencil8 renderbuffers in one
// framebuffer object, read back into an Image. Owns its GL objects; needs the GL
// context that made it to be current. Not on the replicated path.
#pragma once

#include <memory>
#include <string>

#include "base/error.h"
#include "render/image.h"

namespace imc::render {

class Framebuffer {
 public:
  // Errors: "framebuffer 0x10: size outside 1..16384", "framebuffer WxH: status 0x8cd6".
  static base::Result<std::unique_ptr<Framebuffer>> create(int width, int height);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void bind();          // also sets the viewport to the whole target
  Image read_pixels();  // top row first
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  Framebuffer() = default;
  int width_ = 0, height_ = 0;
  unsigned fbo_ = 0, colour_ = 0, depth_ = 0;
};

}  // namespace imc::render
