// The switches of thesis §3.3.2 and the mesh appearance modes change what is drawn:
// environment off, projected shadows, debug edges/vertices, material blending.
#include <doctest/doctest.h>

#include "gl_fixture.h"
#include "render/off_axis.h"
#include "test_scene.h"

namespace imc::render {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;

ScreenGeometry screen_named(int index) {
  return test::screen(test::default_screens(kWidth, kHeight)[index]);
}

glm::vec2 to_pixels(const ViewProjection& vp, glm::vec3 p) {
  const glm::vec4 c = vp.view_projection() * glm::vec4(p, 1.0f);
  return {(c.x / c.w + 1.0f) * 0.5f * kWidth, (1.0f - (c.y / c.w + 1.0f) * 0.5f) * kHeight};
}

double luminance(const std::uint8_t* p) {
  return 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
}

SurfaceArrays flat_square(float half, float height, glm::vec4 color, int n = 8) {
  return test::grid(
      -half, half, -half, half, n, [=](float, float) { return height; },
      [=](float, float) { return color; });
}

template <class Pred>
int count_pixels(const Image& img, Pred pred) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("switching the environment off leaves the clear colour around the mesh") {
  Offscreen& o = test::offscreen();
  const glm::vec3 eye(0.0f, 1.6f, 0.5f);
  FrameInput f;
  const Image with = o.render(screen_named(0), eye, f).value();
  f.options.draw_environment = false;
  const Image without = o.render(screen_named(0), eye, f).value();
  // Upper middle of the front wall: sky with the environment, clear colour without.
  const std::uint8_t* sky = with.at(kWidth / 2, 4);
  const std::uint8_t* none = without.at(kWidth / 2, 4);
  CHECK(sky[2] > 150);
  CHECK(int(none[0]) == 20);
  CHECK(int(none[1]) == 20);
  CHECK(int(none[2]) == 26);
}

TEST_CASE("the mesh casts a projected shadow on the floor, and only when shadows are on") {
  Offscreen& o = test::offscreen();
  SurfaceBuffers square;
  square.upload_all(flat_square(0.1f, 1.0f, glm::vec4(0.8f, 0.8f, 0.8f, 1.0f)));
  const ScreenGeometry floor = screen_named(3);
  const glm::vec3 eye(0.8f, 1.7f, 0.8f);
  FrameInput f;
  f.mesh = &square;
  const Image shadowed = o.render(floor, eye, f).value();
  f.options.draw_shadows = false;
  const Image plain = o.render(floor, eye, f).value();
  CHECK(write_png(shadowed, test::output_dir() + "/shadow_on.png").ok());
  // Where the square's centre falls along the light onto the floor.
  const glm::vec3 l = o.renderer().light_direction();
  const glm::vec3 centre(0.0f, 1.0f, 0.0f);
  const glm::vec3 on_floor = centre - l * (centre.y / l.y);
  const glm::vec2 px = to_pixels(*off_axis(floor, eye), on_floor);
  const int x = static_cast<int>(px.x), y = static_cast<int>(px.y);
  REQUIRE(x > 0);
  REQUIRE(x < kWidth);
  REQUIRE(y > 0);
  REQUIRE(y < kHeight);
  CHECK(luminance(shadowed.at(x, y)) < 0.8 * luminance(plain.at(x, y)));
  // Far from the shadow nothing changes.
  CHECK(luminance(shadowed.at(kWidth - 5, kHeight - 5)) ==
        doctest::Approx(luminance(plain.at(kWidth - 5, kHeight - 5))));
}

TEST_CASE("debug mode draws the edges and the vertices over the surface") {
  Offscreen& o = test::offscreen();
  SurfaceBuffers square;
  square.upload_all(flat_square(0.6f, 0.9f, glm::vec4(0.7f, 0.7f, 0.7f, 1.0f)));
  FrameInput f;
  f.options.draw_environment = false;
  f.options.draw_shadows = false;
  f.mesh = &square;
  const glm::vec3 eye(0.0f, 1.7f, 0.3f);
  const Image plain = o.render(screen_named(3), eye, f).value();
  f.options.debug_mesh = true;
  const Image debug = o.render(screen_named(3), eye, f).value();
  CHECK(write_png(debug, test::output_dir() + "/debug_mesh.png").ok());
  auto edge = [](const std::uint8_t* p) { return p[0] < 40 && p[1] < 40 && p[2] < 40; };
  auto vertex = [](const std::uint8_t* p) { return p[0] > 180 && p[1] < 60 && p[2] < 60; };
  // An 8x8 grid: 9 x 9 vertices of 4x4 px and lines between them.
  CHECK(count_pixels(debug, vertex) > 81 * 8);
  CHECK(count_pixels(plain, vertex) == 0);
  CHECK(count_pixels(debug, edge) > count_pixels(plain, edge) + 1000);
}

TEST_CASE("multi-texture mode reads the vertex RGBA as sand, grass, rock and snow weights") {
  Offscreen& o = test::offscreen();
  FrameInput f;
  f.options.draw_environment = false;
  f.options.draw_shadows = false;
  f.options.multi_texture = true;
  const glm::vec3 eye(0.0f, 1.7f, 0.3f);
  auto mean_colour = [&](glm::vec4 weights) {
    SurfaceBuffers square;
    square.upload_all(flat_square(0.8f, 0.5f, weights));
    f.mesh = &square;
    const Image img = o.render(screen_named(3), eye, f).value();
    glm::dvec3 sum(0.0);
    int n = 0;
    for (int y = kHeight / 2 - 20; y < kHeight / 2 + 20; ++y)
      for (int x = kWidth / 2 - 20; x < kWidth / 2 + 20; ++x, ++n)
        sum += glm::dvec3(img.at(x, y)[0], img.at(x, y)[1], img.at(x, y)[2]);
    return sum / double(n);
  };
  const glm::dvec3 sand = mean_colour({1, 0, 0, 0});
  const glm::dvec3 grass = mean_colour({0, 1, 0, 0});
  const glm::dvec3 snow = mean_colour({0, 0, 0, 1});
  const glm::dvec3 half = mean_colour({1, 0, 0, 1});
  CHECK(sand.r > sand.b + 40.0);    // yellow-brown
  CHECK(grass.g > grass.r + 20.0);  // green
  CHECK(snow.b >= snow.r);          // bluish white
  CHECK(snow.b > sand.b + 60.0);
  // Equal weights of sand and snow land in between.
  CHECK(half.b > sand.b + 20.0);
  CHECK(half.b < snow.b - 20.0);
}

}  // namespace imc::render

namespace imc::render {

// The projected shadow only reaches the floor plane; with shadow mapping the mesh
// also shades the shelf under it, and still the floor.
TEST_CASE("with shadow mapping the mesh's shadow falls on the shelf as well as the floor") {
  Offscreen& o = test::offscreen();
  SurfaceBuffers square;
  square.upload_all(test::grid(
      -1.35f, -1.15f, -0.1f, 0.1f, 4, [](float, float) { return 1.25f; },
      [](float, float) { return glm::vec4(0.8f, 0.8f, 0.8f, 1.0f); }));
  const ScreenGeometry left = screen_named(1);
  const glm::vec3 eye(0.0f, 1.7f, 0.3f);
  FrameInput f;
  f.mesh = &square;
  const Image projected = o.render(left, eye, f).value();
  f.options.shadow_mapping = true;
  const Image mapped = o.render(left, eye, f).value();
  CHECK(write_png(mapped, test::output_dir() + "/shadow_map_shelf.png").ok());
  const glm::vec3 l = o.renderer().light_direction();
  const glm::vec3 centre(-1.25f, 1.25f, 0.0f);
  const float board = o.renderer().layout().shelf_top_m;
  const glm::vec3 on_board = centre - l * ((centre.y - board) / l.y);
  const glm::vec2 px = to_pixels(*off_axis(left, eye), on_board);
  const int x = static_cast<int>(px.x), y = static_cast<int>(px.y);
  REQUIRE(x > 0);
  REQUIRE(x < kWidth);
  REQUIRE(y > 0);
  REQUIRE(y < kHeight);
  CHECK(luminance(mapped.at(x, y)) < 0.8 * luminance(projected.at(x, y)));
  // Far from the shadow, both agree.
  CHECK(luminance(mapped.at(5, 5)) == doctest::Approx(luminance(projected.at(5, 5))).epsilon(0.02));
}

TEST_CASE("shadow mapping still shades the floor under the mesh") {
  Offscreen& o = test::offscreen();
  SurfaceBuffers square;
  square.upload_all(flat_square(0.1f, 1.0f, glm::vec4(0.8f, 0.8f, 0.8f, 1.0f)));
  const ScreenGeometry floor = screen_named(3);
  const glm::vec3 eye(0.8f, 1.7f, 0.8f);
  FrameInput f;
  f.mesh = &square;
  f.options.shadow_mapping = true;
  const Image mapped = o.render(floor, eye, f).value();
  f.options.draw_shadows = false;
  const Image plain = o.render(floor, eye, f).value();
  const glm::vec3 l = o.renderer().light_direction();
  const glm::vec3 on_floor = glm::vec3(0.0f, 1.0f, 0.0f) - l * (1.0f / l.y);
  const glm::vec2 px = to_pixels(*off_axis(floor, eye), on_floor);
  CHECK(luminance(mapped.at(int(px.x), int(px.y))) <
        0.8 * luminance(plain.at(int(px.x), int(px.y))));
}

}  // namespace imc::render
