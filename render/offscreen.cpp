#include "render/offscreen.h"

#include <epoxy/gl.h>

namespace imc::render {

Offscreen::Created Offscreen::create(const EnvironmentLayout& layout) {
  Created out;
  GlContext::Created ctx = GlContext::create({});
  if (!ctx.context) {
    out.error = ctx.error;
    return out;
  }
  std::unique_ptr<Offscreen> o(new Offscreen());
  o->context_ = std::move(ctx.context);
  ViewRenderer::Created r = ViewRenderer::create(layout);
  if (!r.renderer) {
    out.error = r.error;
    return out;
  }
  o->renderer_ = std::move(r.renderer);
  out.offscreen = std::move(o);
  return out;
}

Offscreen::Rendered Offscreen::render(const ScreenGeometry& screen, glm::vec3 eye,
                                      FrameInput frame) {
  const auto vp = off_axis(screen, eye);
  if (!vp) {
    Rendered out;
    out.error = "screen '" + screen.name + "': the eye is not in front of it";
    return out;
  }
  frame.view_projection = *vp;
  frame.eye = eye;
  return render(screen.width_px, screen.height_px, std::move(frame));
}

Offscreen::Rendered Offscreen::render(int width, int height, FrameInput frame) {
  Rendered out;
  context_->make_current();
  if (!framebuffer_ || framebuffer_->width() != width || framebuffer_->height() != height) {
    framebuffer_.reset();
    Framebuffer::Created fb = Framebuffer::create(width, height);
    if (!fb.framebuffer) {
      out.error = fb.error;
      return out;
    }
    framebuffer_ = std::move(fb.framebuffer);
  }
  framebuffer_->bind();
  renderer_->draw(frame);
  glFinish();
  out.image = framebuffer_->read_pixels();
  return out;
}

}  // namespace imc::render
