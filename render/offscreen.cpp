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

Offscreen::Rendered Offscreen::render(const ScreenGeometry& screen, glm::vec3 eye, FrameInput frame) {
  Rendered out;
  context_->make_current();
  const auto vp = off_axis(screen, eye);
  if (!vp) {
    out.error = "screen '" + screen.name + "': the eye is not in front of it";
    return out;
  }
  if (!framebuffer_ || framebuffer_->width() != screen.width_px || framebuffer_->height() != screen.height_px) {
    framebuffer_.reset();
    Framebuffer::Created fb = Framebuffer::create(screen.width_px, screen.height_px);
    if (!fb.framebuffer) {
      out.error = fb.error;
      return out;
    }
    framebuffer_ = std::move(fb.framebuffer);
  }
  frame.view_projection = *vp;
  frame.eye = eye;
  framebuffer_->bind();
  renderer_->draw(frame);
  glFinish();
  out.image = framebuffer_->read_pixels();
  return out;
}

}  // namespace imc::render
