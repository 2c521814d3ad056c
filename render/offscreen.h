// Offscreen rendering of DAVE views: a hidden GL 3.3 context, a framebuffer sized to
// each screen's pixels, and a ViewRenderer; turns (screen, eye, frame) into an Image.
// Used by tests, thumbnails and headless screenshots. Owns the context; one thread.
// Not on the replicated path.
#pragma once

#include <memory>

#include "base/error.h"
#include "render/framebuffer.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/off_axis.h"
#include "render/view_renderer.h"

namespace imc::render {

class Offscreen {
 public:
  // Errors: the context's or the renderer's (GlContext::create, ViewRenderer::create).
  static base::Result<std::unique_ptr<Offscreen>> create(const EnvironmentLayout& layout = {});

  ViewRenderer& renderer() { return *renderer_; }
  GlContext& context() { return *context_; }

  // Fills frame.view_projection and frame.eye from the screen and eye, renders at the
  // screen's resolution and reads the pixels back. Errors: the eye behind the screen
  // ("screen 'front': the eye is not in front of it"), a framebuffer refused.
  base::Result<Image> render(const ScreenGeometry& screen, glm::vec3 eye, FrameInput frame);
  // Renders `frame` as given (its view_projection and eye already set) at width x height.
  base::Result<Image> render(int width, int height, FrameInput frame);

 private:
  Offscreen() = default;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Framebuffer> framebuffer_;
  std::unique_ptr<ViewRenderer> renderer_;
};

}  // namespace imc::render
