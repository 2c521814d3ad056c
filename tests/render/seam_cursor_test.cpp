// Rendered checks of the geometry: a bar crossing the front-left corner meets itself
// at the seam of the two images, and the cursor disk has its configured radius on a
// flat landscape (measured in pixels against the projection).
#include <cmath>
#include <optional>

#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "render/off_axis.h"
#include "test_scene.h"

namespace imc::render {
namespace {

constexpr int kWidth = 480;
constexpr int kHeight = 360;

bool is_red(const std::uint8_t* p) {
  return p[0] > 200 && p[1] < 60 && p[2] < 60;
}
bool is_white(const std::uint8_t* p) {
  return p[0] > 235 && p[1] > 235 && p[2] > 235;
}

// Mean row of the red pixels in column x, or nullopt when there are none.
std::optional<double> red_row(const Image& img, int x) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    if (is_red(img.at(x, y))) {
      sum += y;
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

// Pixel coordinates (x right, y down, pixel centres at +0.5) of a room point.
glm::vec2 to_pixels(const ViewProjection& vp, glm::vec3 p, int w, int h) {
  const glm::vec4 c = vp.view_projection() * glm::vec4(p, 1.0f);
  return {(c.x / c.w + 1.0f) * 0.5f * float(w), (1.0f - (c.y / c.w + 1.0f) * 0.5f) * float(h)};
}

}  // namespace

TEST_CASE("a bar crossing from the front wall to the left wall is continuous at the seam") {
  Offscreen& o = test::offscreen();
  const auto screens = test::default_screens(kWidth, kHeight);
  const ScreenGeometry front = test::screen(screens[0]);
  const ScreenGeometry left = test::screen(screens[1]);
  // A 3 cm bar from in front of the front wall to in front of the left wall.
  const glm::vec3 a(0.4f, 1.0f, -1.0f), b(-1.5f, 1.8f, -0.9f);
  const glm::vec3 axis = b - a;
  glm::mat4 model(1.0f);
  model[0] = glm::vec4(axis, 0.0f);
  const glm::vec3 side = glm::normalize(glm::cross(axis, glm::vec3(0, 1, 0))) * 0.03f;
  model[1] = glm::vec4(glm::normalize(glm::cross(side, axis)) * 0.03f, 0.0f);
  model[2] = glm::vec4(side, 0.0f);
  model[3] = glm::vec4((a + b) * 0.5f, 1.0f);
  Triangles box;
  add_box(box, glm::mat4(1.0f), {1.0f, 0.0f, 0.0f, 1.0f});
  GpuBatch bar;
  bar.upload(box, Primitive::triangles);
  for (const glm::vec3 head : {glm::vec3(0.0f, 1.7f, 0.0f), glm::vec3(0.6f, 1.5f, 0.8f)}) {
    for (config::Eye eye : {config::Eye::left, config::Eye::right}) {
      Pose pose;
      pose.position = head;
      const glm::vec3 e = eye_position(pose, eye, 0.065f);
      FrameInput f;
      f.options.draw_environment = false;
      f.overlays.push_back({&bar, model, glm::vec4(1.0f), false});
      const auto on_front = o.render(front, e, f);
      const auto on_left = o.render(left, e, f);
      REQUIRE_MESSAGE(on_front.ok(), on_front.error());
      REQUIRE_MESSAGE(on_left.ok(), on_left.error());
      // The front wall's left column and the left wall's right column are the seam.
      const auto row_front = red_row(on_front.value(), 0);
      const auto row_left = red_row(on_left.value(), kWidth - 1);
      CAPTURE(head.x);
      REQUIRE(row_front.has_value());
      REQUIRE(row_left.has_value());
      CHECK(std::fabs(*row_front - *row_left) <= 1.5);
      // And the bar really spans both images (it is not just touching the corner).
      CHECK(red_row(on_front.value(), kWidth / 8).has_value());
      CHECK(red_row(on_left.value(), kWidth - kWidth / 8).has_value());
    }
  }
}

namespace {
struct CursorShot {
  Image image;
  glm::vec2 centre_px;
  float radius_px = 0.0f;  // expected, from the projection
};

CursorShot shoot_cursor(bool dragging, bool use_shaders) {
  Offscreen& o = test::offscreen();
  const ScreenGeometry floor = test::screen(test::default_screens(kWidth, kHeight)[3]);
  const float height = 0.8f;
  SurfaceBuffers flat;
  flat.upload_all(test::grid(
      -1.2f, 1.2f, -1.2f, 0.6f, 24, [&](float, float) { return height; },
      [](float, float) { return glm::vec4(0.35f, 0.4f, 0.45f, 1.0f); }));
  FrameInput f;
  f.options.draw_environment = false;
  f.options.draw_shadows = false;
  f.options.use_shaders = use_shaders;
  f.mesh = &flat;
  f.view.cursor = {true, {0.1f, height, -0.3f}, 0.3f, dragging};
  const glm::vec3 eye(0.2f, 1.7f, 0.4f);
  const auto r = o.render(floor, eye, f);
  REQUIRE_MESSAGE(r.ok(), r.error());
  const ViewProjection vp = *off_axis(floor, eye);
  CursorShot s;
  s.image = r.value();
  s.centre_px = to_pixels(vp, f.view.cursor.position, kWidth, kHeight);
  const glm::vec2 edge =
      to_pixels(vp, f.view.cursor.position + glm::vec3(0.3f, 0, 0), kWidth, kHeight);
  s.radius_px = glm::length(edge - s.centre_px);
  return s;
}

// Half the distance between the outermost white pixels on the row through the centre.
float measured_radius(const CursorShot& s) {
  const int y = static_cast<int>(s.centre_px.y);
  const int cx = static_cast<int>(s.centre_px.x);
  int left = -1, right = -1;
  for (int x = cx; x >= 0; --x) {
    if (is_white(s.image.at(x, y)))
      left = x;
    else if (left >= 0)
      break;
  }
  for (int x = cx; x < s.image.width; ++x) {
    if (is_white(s.image.at(x, y)))
      right = x;
    else if (right >= 0)
      break;
  }
  REQUIRE(left >= 0);
  REQUIRE(right >= 0);
  return 0.5f * float(right - left);
}
}  // namespace

TEST_CASE("the cursor disk has the configured radius on a flat landscape") {
  const CursorShot s = shoot_cursor(false, true);
  CHECK(write_png(s.image, test::output_dir() + "/cursor_flat.png").ok());
  // Seen from 0.9 m above a 0.8 m high plane onto the floor screen: about 82 px.
  CHECK(s.radius_px > 70.0f);
  CHECK(measured_radius(s) == doctest::Approx(s.radius_px).epsilon(0.02));
}

TEST_CASE("the cursor disk gets more transparent while dragging") {
  const CursorShot idle = shoot_cursor(false, true);
  const CursorShot drag = shoot_cursor(true, true);
  const int cx = static_cast<int>(idle.centre_px.x), cy = static_cast<int>(idle.centre_px.y);
  // Yellow = red and green well above blue; the centre is less yellow while dragging.
  auto yellowness = [&](const Image& img) {
    const std::uint8_t* p = img.at(cx, cy);
    return 0.5 * (p[0] + p[1]) - p[2];
  };
  CHECK(yellowness(idle.image) > yellowness(drag.image) + 20.0);
  // The white ring stays, so the radius reads the same.
  CHECK(measured_radius(drag) == doctest::Approx(drag.radius_px).epsilon(0.02));
}

TEST_CASE("with shaders off the cursor is still a white circle of its radius") {
  const CursorShot s = shoot_cursor(false, false);
  CHECK(write_png(s.image, test::output_dir() + "/cursor_no_shaders.png").ok());
  // The ring faces the eye rather than lying on the plane, so allow 10%.
  CHECK(measured_radius(s) == doctest::Approx(s.radius_px).epsilon(0.1));
}

}  // namespace imc::render
