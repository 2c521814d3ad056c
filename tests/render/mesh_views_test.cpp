// The eight DAVE views (4 screens x 2 eyes) of a test scene built through the mesh
// API against golden images; sharp edges kept by the per-corner normals; a shown window.
#include <doctest/doctest.h>
#include <epoxy/gl.h>

#include "gl_fixture.h"
#include "mesh/normals.h"
#include "mesh/primitives.h"
#include "render/camera.h"
#include "render/mesh_surface.h"
#include "render/off_axis.h"
#include "test_scene.h"

namespace imc::render {
namespace {

constexpr int kWidth = 400;  // 1400x1050 scaled down: same 4:3 frustum, faster tests
constexpr int kHeight = 300;

// The mesh landscape primitive raised into a bumpy, painted hill with corner normals,
// drawn through MeshSurface: the path a replica takes.
struct Scene {
  mesh::Mesh mesh;
  MeshSurface surface;
  SurfaceBuffers buffers;
  Scene() {
    auto built = mesh::make_landscape(1.8f, 1.8f, {0.0f, 0.55f, 0.0f}, mesh::TessellationParams{});
    REQUIRE_MESSAGE(built.ok(), built.error());
    mesh = std::move(*built);
    for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i) {
      const mesh::VertexId v(i);
      if (!mesh.is_live(v)) continue;
      const glm::vec3 p = mesh.position(v);
      mesh.set_position(v, {p.x, test::hill_height(p.x, p.z), p.z});
      mesh.set_color(v, test::hill_color(p.x, p.z));
    }
    mesh::compute_normals(mesh);
    surface.sync(mesh, buffers);
  }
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
      auto r = o.render(g, e, golden_frame(scene.buffers));
      REQUIRE_MESSAGE(r.ok(), r.error());
      test::check_golden(r.value(),
                         "view_" + s.name + (eye == config::Eye::left ? "_left" : "_right"));
    }
  }
}

}  // namespace imc::render

namespace imc::render {

TEST_CASE("a shown, undecorated, placed window draws a view into itself") {
  auto created_w = GlContext::create({200, 150, true, false, 30, 40, "front:left"});
  REQUIRE_MESSAGE(created_w.ok(), created_w.error());
  std::unique_ptr<GlContext> window = std::move(created_w.value());
  auto created_r = ViewRenderer::create();
  REQUIRE_MESSAGE(created_r.ok(), created_r.error());
  std::unique_ptr<ViewRenderer> renderer = std::move(created_r.value());
  const ScreenGeometry front = test::screen(test::default_screens(200, 150)[0]);
  FrameInput f;
  f.eye = {0.0f, 1.6f, 0.5f};
  f.view_projection = *off_axis(front, f.eye);
  window->bind_window_framebuffer();
  renderer->draw(f);
  std::uint8_t sky[4] = {0, 0, 0, 0};
  glReadPixels(100, 145, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, sky);  // near the top: sky
  CHECK(int(sky[2]) > 150);
  window->swap_buffers();
  window->poll_events();
  CHECK_FALSE(window->should_close());
  renderer.reset();  // its GL objects belong to this window's context, still current
  window.reset();
  test::offscreen().context().make_current();  // leave the shared fixture current
}

}  // namespace imc::render

namespace imc::render {

// A cube primitive has sharp edges: its faces meet at a crease in brightness, while
// the sphere's shading is continuous everywhere (per-corner normals, thesis §2.2.3).
TEST_CASE("sharp edges stay sharp, smooth surfaces stay smooth") {
  Offscreen& o = test::offscreen();
  auto shoot = [&](mesh::Shape shape) {
    auto built = mesh::make_primitive(shape, 0.4f, {0.0f, 1.0f, 0.0f}, mesh::TessellationParams{});
    REQUIRE_MESSAGE(built.ok(), built.error());
    mesh::Mesh m = std::move(*built);
    mesh::compute_normals(m);
    MeshSurface surface;
    SurfaceBuffers buffers;
    surface.sync(m, buffers);
    FrameInput f;
    f.options.draw_environment = false;
    f.options.draw_shadows = false;
    f.mesh = &buffers;
    // Looking straight at the +z face, from slightly above: the top face shows too.
    f.eye = {0.0f, 1.9f, 1.6f};
    f.view_projection = look_at_camera(f.eye, {0.0f, 1.0f, 0.0f}, 40.0f, 1.0f);
    const auto r = o.render(200, 200, f);
    REQUIRE_MESSAGE(r.ok(), r.error());
    return r.value();
  };
  auto column_jump = [](const Image& img) {
    // The largest luminance step between vertical neighbours down the middle column
    // inside the object.
    double best = 0.0;
    for (int y = 20; y < 180; ++y) {
      const std::uint8_t* a = img.at(100, y);
      const std::uint8_t* b = img.at(100, y + 1);
      if ((a[0] == 20 && a[2] == 26) || (b[0] == 20 && b[2] == 26)) continue;  // background
      const double la = 0.3 * a[0] + 0.59 * a[1] + 0.11 * a[2];
      const double lb = 0.3 * b[0] + 0.59 * b[1] + 0.11 * b[2];
      best = std::max(best, std::abs(la - lb));
    }
    return best;
  };
  const Image cube = shoot(mesh::Shape::cube);
  const Image sphere = shoot(mesh::Shape::sphere);
  CHECK(write_png(cube, test::output_dir() + "/sharp_cube.png").ok());
  CHECK(write_png(sphere, test::output_dir() + "/smooth_sphere.png").ok());
  MESSAGE("crease step " << column_jump(cube) << ", sphere step " << column_jump(sphere));
  CHECK(column_jump(cube) > 25.0);
  CHECK(column_jump(sphere) < 16.0);
}

}  // namespace imc::render

namespace imc::render {

// The check, on the replica's path: the landscape primitive (flat, y = 0.8 m)
// through MeshSurface, seen on the floor screen; the white ring's pixel radius equals
// the configured radius projected through the floor view's matrices.
TEST_CASE("on a flat landscape primitive the cursor disk has the configured radius") {
  Offscreen& o = test::offscreen();
  auto built = mesh::make_landscape(2.4f, 1.8f, {0.0f, 0.8f, -0.3f}, mesh::TessellationParams{});
  REQUIRE_MESSAGE(built.ok(), built.error());
  mesh::Mesh m = std::move(*built);
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    if (m.is_live(mesh::VertexId(i))) m.set_color(mesh::VertexId(i), {0.3f, 0.35f, 0.4f, 1.0f});
  }
  mesh::compute_normals(m);
  MeshSurface surface;
  SurfaceBuffers buffers;
  surface.sync(m, buffers);
  constexpr int kW = 480, kH = 360;
  const ScreenGeometry floor = test::screen(test::default_screens(kW, kH)[3]);
  for (const float radius : {0.15f, 0.3f}) {
    FrameInput f;
    f.options.draw_environment = false;
    f.options.draw_shadows = false;
    f.mesh = &buffers;
    f.view.cursor = {true, {0.1f, 0.8f, -0.3f}, radius, false};
    const glm::vec3 eye(0.2f, 1.7f, 0.4f);
    const auto r = o.render(floor, eye, f);
    REQUIRE_MESSAGE(r.ok(), r.error());
    const ViewProjection vp = *off_axis(floor, eye);
    auto px = [&](glm::vec3 p) {
      const glm::vec4 c = vp.view_projection() * glm::vec4(p, 1.0f);
      return glm::vec2((c.x / c.w + 1.0f) * 0.5f * kW, (1.0f - (c.y / c.w + 1.0f) * 0.5f) * kH);
    };
    const glm::vec2 centre = px(f.view.cursor.position);
    const float expected =
        glm::length(px(f.view.cursor.position + glm::vec3(radius, 0, 0)) - centre);
    const int y = int(centre.y);
    auto white = [&](int x) {
      const std::uint8_t* p = r.value().at(x, y);
      return p[0] > 235 && p[1] > 235 && p[2] > 235;
    };
    int left = -1, right = -1;
    for (int x = int(centre.x); x >= 0 && !(left >= 0 && !white(x)); --x)
      if (white(x)) left = x;
    for (int x = int(centre.x); x < kW && !(right >= 0 && !white(x)); ++x)
      if (white(x)) right = x;
    REQUIRE(left >= 0);
    REQUIRE(right >= 0);
    CAPTURE(radius);
    CHECK(0.5f * float(right - left) == doctest::Approx(expected).epsilon(0.02));
  }
}

}  // namespace imc::render

namespace imc::render {

// Shadow mapping on the golden hill: the mesh shadows itself only where the light is
// really blocked, so no "shadow acne" speckles over the lit surface.
TEST_CASE("shadow mapping leaves the lit surface of the hill lit") {
  Offscreen& o = test::offscreen();
  Scene scene;
  const ScreenGeometry floor = test::screen(test::default_screens(kWidth, kHeight)[3]);
  const glm::vec3 e = eye_position(test::golden_view().head, config::Eye::left, 0.065f);
  FrameInput f = golden_frame(scene.buffers);
  f.view.cursor.visible = false;
  const Image projected = o.render(floor, e, f).value();
  f.options.shadow_mapping = true;
  const Image mapped = o.render(floor, e, f).value();
  CHECK(write_png(mapped, test::output_dir() + "/shadow_map_hill.png").ok());
  int darker = 0, total = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t* a = projected.at(x, y);
      const std::uint8_t* b = mapped.at(x, y);
      const double la = 0.3 * a[0] + 0.59 * a[1] + 0.11 * a[2],
                   lb = 0.3 * b[0] + 0.59 * b[1] + 0.11 * b[2];
      darker += lb < 0.85 * la ? 1 : 0;
      ++total;
    }
  }
  MESSAGE("pixels darker with the shadow map: " << darker << " of " << total);
  CHECK(darker < total / 20);
}

}  // namespace imc::render
