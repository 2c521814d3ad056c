// The tracking simulator's window: markers drawn where the poses put them, the room
// outline visible, and the glasses' own view looking along the head.
#include "render/tracksim_view.h"

#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "test_scene.h"

namespace imc::render {
namespace {
constexpr int kW = 320, kH = 240;

std::vector<ScreenGeometry> room() {
  std::vector<ScreenGeometry> out;
  for (const config::Screen& s : test::default_screens(1400, 1050)) out.push_back(test::screen(s));
  return out;
}

glm::ivec2 to_pixels(const ViewProjection& vp, glm::vec3 p) {
  const glm::vec4 c = vp.view_projection() * glm::vec4(p, 1.0f);
  return {int((c.x / c.w + 1.0f) * 0.5f * kW), int((1.0f - (c.y / c.w + 1.0f) * 0.5f) * kH)};
}

// Pixels within `r` of (x, y) whose colour satisfies pred.
template <class Pred>
int near(const Image& img, glm::ivec2 at, int r, Pred pred) {
  int n = 0;
  for (int y = std::max(0, at.y - r); y < std::min(img.height, at.y + r + 1); ++y)
    for (int x = std::max(0, at.x - r); x < std::min(img.width, at.x + r + 1); ++x)
      n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}
}  // namespace

TEST_CASE("the overview shows the glasses and the joystick where their poses are") {
  Offscreen& o = test::offscreen();
  o.context().make_current();
  TrackSimView view(room());
  TrackSimState s;
  s.glasses.position = {-0.5f, 1.7f, 0.6f};
  s.joystick.position = {0.4f, 1.2f, -0.2f};
  const FrameInput f = view.overview(s, float(kW) / float(kH));
  const auto r = o.render(kW, kH, f);
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK(write_png(r.value(), test::output_dir() + "/tracksim_overview.png").ok());
  auto cyan = [](const std::uint8_t* p) { return p[0] < 90 && p[1] > 120 && p[2] > 120; };
  auto blue = [](const std::uint8_t* p) { return p[2] > 120 && p[0] < 80 && p[1] < 110; };
  CHECK(near(r.value(), to_pixels(f.view_projection, s.glasses.position), 4, cyan) > 3);
  CHECK(near(r.value(), to_pixels(f.view_projection, s.joystick.position), 4, blue) > 3);
  // Swapped poses: the markers move.
  std::swap(s.glasses.position, s.joystick.position);
  const Image swapped = o.render(kW, kH, view.overview(s, float(kW) / float(kH))).value();
  CHECK(near(swapped, to_pixels(f.view_projection, s.glasses.position), 4, cyan) > 3);
  CHECK(near(swapped, to_pixels(f.view_projection, s.glasses.position), 4, blue) == 0);
}

TEST_CASE("the glasses' view looks along the head and sees the joystick in front") {
  Offscreen& o = test::offscreen();
  o.context().make_current();
  TrackSimView view(room());
  TrackSimState s;
  s.glasses.position = {0.0f, 1.7f, 0.5f};
  s.joystick.position = {0.0f, 1.7f, -0.3f};  // straight ahead
  s.trigger = 1.0f;                           // pulled: orange
  const auto r = o.render(kW, kH, view.glasses_view(s, float(kW) / float(kH)));
  REQUIRE_MESSAGE(r.ok(), r.error());
  auto orange = [](const std::uint8_t* p) {
    return p[0] > 150 && p[1] > 60 && p[1] < 170 && p[2] < 80;
  };
  CHECK(near(r.value(), {kW / 2, kH / 2}, 6, orange) > 10);
}

}  // namespace imc::render
