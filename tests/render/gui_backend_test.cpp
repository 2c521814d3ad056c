// The ImGui GLFW + OpenGL 3 backends draw the master GUI into a framebuffer.
#include "render/gui_backend.h"

#include <doctest/doctest.h>
#include <epoxy/gl.h>

#include "gl_fixture.h"
#include "render/framebuffer.h"
#include "render/master_gui.h"

namespace imc::render {

TEST_CASE("the master GUI draws over the scene through the ImGui backends") {
  Offscreen& o = test::offscreen();
  o.context().make_current();
  auto b = GuiBackend::create(o.context().window(), false);
  REQUIRE_MESSAGE(b.ok(), b.error());
  auto fb = Framebuffer::create(64, 64);  // the hidden window is 64 x 64
  REQUIRE_MESSAGE(fb.ok(), fb.error());
  fb.value()->bind();
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  MasterGui gui;
  MasterGuiState s;
  s.info_bar = false;
  for (int frame = 0; frame < 2; ++frame) {  // the first frame only sizes the windows
    b.value()->begin_frame();
    gui.draw(s);
    b.value()->end_frame();
  }
  glFinish();
  const Image img = fb.value()->read_pixels();
  // The menu window (top left, at 10,10) is no longer black.
  const std::uint8_t* p = img.at(20, 20);
  CHECK(int(p[0]) + p[1] + p[2] > 30);
  CHECK(gui.item_rect("Modeller").has_value());
}

}  // namespace imc::render
