#include "render/offscreen.h"

#include <epoxy/gl.h>

namespace imc::render {

base::Result<std::unique_ptr<Offscreen>> Offscreen::create(const EnvironmentLayout& layout) {
  auto ctx = GlContext::create({});
  if (!ctx) return std::move(ctx).error();
  std::unique_ptr<Offscreen> o(new Offscreen());
  o->context_ = std::move(ctx.value());
  auto r = ViewRenderer::create(layout);
  if (!r) return std::move(r).error();
  o->renderer_ = std::move(r.value());
  return o;
}

base::Result<Image> Offscreen::render(const ScreenGeometry& screen, glm::vec3 eye,
                                      FrameInput frame) {
  const auto vp = off_axis(screen, eye);
  if (!vp) {
    return base::Error{base::ErrorKind::invalid_argument,
                       "screen '" + screen.name + "'",
                       {},
                       "the eye is not in front of it"};
  }
  frame.view_projection = *vp;
  frame.eye = eye;
  return render(screen.width_px, screen.height_px, std::move(frame));
}

base::Result<Image> Offscreen::render(int width, int height, FrameInput frame) {
  context_->make_current();
  if (!framebuffer_ || framebuffer_->width() != width || framebuffer_->height() != height) {
    framebuffer_.reset();
    auto fb = Framebuffer::create(width, height);
    if (!fb) return std::move(fb).error();
    framebuffer_ = std::move(fb.value());
  }
  framebuffer_->bind();
  renderer_->draw(frame);
  glFinish();
  return framebuffer_->read_pixels();
}

}  // namespace imc::render
