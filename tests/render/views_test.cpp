// The eight DAVE views (4 screens x 2 eyes) of a test scene against golden images,
// and the switches of thesis §3.3.2 changing what is drawn.
#include <doctest/doctest.h>
#include <epoxy/gl.h>

#include "gl_fixture.h"
#include "render/off_axis.h"
#include "test_scene.h"

namespace imc::render {
namespace {

constexpr int kWidth = 400;   // 1400x1050 scaled down: same 4:3 frustum, faster tests
constexpr int kHeight = 300;

struct Scene {
  SurfaceBuffers buffers;
  Scene() { buffers.upload_all(test::hill()); }
};

FrameInput golden_frame(const SurfaceBuffers& mesh) {
  FrameInput f;
  f.view = test::golden_view();
  f.mesh = &mesh;
  return f;
}

}  // namespace

TEST_CASE("the offscreen context is OpenGL 3.3 core or later") {
  Offscreen& o = test::offscreen();
  MESSAGE("GL " << o.context().version() << " on " << o.context().renderer());
  CHECK(o.context().version().find("Core Profile") != std::string::npos);
}

TEST_CASE("the eight views of the test scene match their golden images") {
  Offscreen& o = test::offscreen();
  o.renderer().set_tools(test::golden_tools());
  o.renderer().set_info_screen(test::golden_info());
  o.renderer().set_gallery(test::golden_gallery());
  Scene scene;
  const ViewState view = test::golden_view();
  for (const config::Screen& s : test::default_screens(kWidth, kHeight)) {
    for (config::Eye eye : {config::Eye::left, config::Eye::right}) {
      const ScreenGeometry g = test::screen(s);
      const glm::vec3 e = eye_position(view.head, eye, 0.065f);
      Offscreen::Rendered r = o.render(g, e, golden_frame(scene.buffers));
      REQUIRE_MESSAGE(r.error.empty(), r.error);
      test::check_golden(r.image, "view_" + s.name + (eye == config::Eye::left ? "_left" : "_right"));
    }
  }
}

}  // namespace imc::render

namespace imc::render {

TEST_CASE("a shown, undecorated, placed window draws a view into itself") {
  GlContext::Created w = GlContext::create({200, 150, true, false, 30, 40, "front:left"});
  REQUIRE_MESSAGE(w.context != nullptr, w.error);
  ViewRenderer::Created r = ViewRenderer::create();
  REQUIRE_MESSAGE(r.renderer != nullptr, r.error);
  const ScreenGeometry front = test::screen(test::default_screens(200, 150)[0]);
  FrameInput f;
  f.eye = {0.0f, 1.6f, 0.5f};
  f.view_projection = *off_axis(front, f.eye);
  w.context->bind_window_framebuffer();
  r.renderer->draw(f);
  std::uint8_t sky[4] = {0, 0, 0, 0};
  glReadPixels(100, 145, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, sky);  // near the top: sky
  CHECK(int(sky[2]) > 150);
  w.context->swap_buffers();
  w.context->poll_events();
  CHECK_FALSE(w.context->should_close());
  r.renderer.reset();  // its GL objects belong to this window's context, still current
  w.context.reset();
  test::offscreen().context().make_current();  // leave the shared fixture current
}

}  // namespace imc::render
