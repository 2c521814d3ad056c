// Off-axis projection: frustum symmetry, screen mapping, and the seam between walls.
#include "render/off_axis.h"

#include <cmath>

#include <doctest/doctest.h>
#include <glm/gtc/quaternion.hpp>

#include "config/config.h"

namespace imc::render {
namespace {

config::Screen front_screen() {
  return {"front", {-1.65, 0.0, -1.65}, {1.65, 0.0, -1.65}, {-1.65, 2.475, -1.65}, 1400, 1050};
}
config::Screen left_screen() {
  return {"left", {-1.65, 0.0, 1.65}, {-1.65, 0.0, -1.65}, {-1.65, 2.475, 1.65}, 1400, 1050};
}
config::Screen floor_screen() {
  return {"floor", {-1.65, 0.0, 0.825}, {1.65, 0.0, 0.825}, {-1.65, 0.0, -1.65}, 1400, 1050};
}

ScreenGeometry geometry(const config::Screen& s) {
  const auto r = screen_from_config(s);
  REQUIRE_MESSAGE(r.ok(), r.error());
  return r.value();
}

// Room point -> (u, v) on the screen through the matrices, as the GPU computes it.
glm::vec2 project_uv(const ViewProjection& vp, glm::vec3 p) {
  const glm::vec4 clip = vp.view_projection() * glm::vec4(p, 1.0f);
  return {(clip.x / clip.w + 1.0f) * 0.5f, (clip.y / clip.w + 1.0f) * 0.5f};
}

}  // namespace

TEST_CASE("screen frames follow the corners and point into the room") {
  const ScreenGeometry front = geometry(front_screen());
  CHECK(front.normal.z == doctest::Approx(1.0f));
  CHECK(front.width_m == doctest::Approx(3.3f));
  CHECK(front.height_m == doctest::Approx(2.475f));
  CHECK(geometry(left_screen()).normal.x == doctest::Approx(1.0f));
  CHECK(geometry(floor_screen()).normal.y == doctest::Approx(1.0f));
}

TEST_CASE("bad screen corners are reported with the screen's name") {
  config::Screen flat = front_screen();
  flat.upper_left = flat.lower_left;
  CHECK(screen_from_config(flat).error().message().rfind("screen 'front': degenerate corners", 0) ==
        0);
  config::Screen skew = front_screen();
  skew.upper_left = {-1.0, 2.475, -1.65};
  CHECK(screen_from_config(skew).error().message().rfind(
            "screen 'front': edges are not at right angles", 0) == 0);
  config::Screen nopx = front_screen();
  nopx.width_px = 0;
  CHECK(screen_from_config(nopx).error().message() ==
        "screen 'front': resolution 0x1050 is not positive");
}

TEST_CASE("a head on the screen's centre normal gives a symmetric frustum") {
  const ScreenGeometry front = geometry(front_screen());
  const auto vp = off_axis(front, glm::vec3(0.0f, 1.2375f, 0.5f));
  REQUIRE(vp.has_value());
  CHECK(vp->left == doctest::Approx(-vp->right));
  CHECK(vp->bottom == doctest::Approx(-vp->top));
  // Distance 2.15 m, half width 1.65 m: right/near = 1.65/2.15.
  CHECK(vp->right / vp->near_m == doctest::Approx(1.65f / 2.15f));
}

TEST_CASE("an off-centre head gives an asymmetric frustum that still hits the corners") {
  const ScreenGeometry front = geometry(front_screen());
  const glm::vec3 eye(0.7f, 1.7f, 0.3f);
  const auto vp = off_axis(front, eye);
  REQUIRE(vp.has_value());
  CHECK(vp->left != doctest::Approx(-vp->right));
  const glm::vec2 ll = project_uv(*vp, front.lower_left);
  const glm::vec2 ur = project_uv(*vp, front.lower_right + front.up * front.height_m);
  CHECK(ll.x == doctest::Approx(0.0f).epsilon(1e-4));
  CHECK(ll.y == doctest::Approx(0.0f).epsilon(1e-4));
  CHECK(ur.x == doctest::Approx(1.0f).epsilon(1e-4));
  CHECK(ur.y == doctest::Approx(1.0f).epsilon(1e-4));
  // Any point projects where the eye's ray meets the screen plane.
  const glm::vec3 p(-0.3f, 0.9f, -0.4f);
  const glm::vec2 through_matrix = project_uv(*vp, p);
  const auto through_ray = screen_uv(front, eye, p);
  REQUIRE(through_ray.has_value());
  CHECK(through_matrix.x == doctest::Approx(through_ray->x).epsilon(1e-4));
  CHECK(through_matrix.y == doctest::Approx(through_ray->y).epsilon(1e-4));
}

TEST_CASE("an eye behind the screen has no projection") {
  const ScreenGeometry front = geometry(front_screen());
  CHECK_FALSE(off_axis(front, glm::vec3(0.0f, 1.0f, -2.0f)).has_value());
}

TEST_CASE("eyes sit half the separation either side along the head's right axis") {
  Pose head;
  head.position = {0.0f, 1.7f, 0.0f};
  CHECK(eye_position(head, config::Eye::left, 0.064f).x == doctest::Approx(-0.032f));
  CHECK(eye_position(head, config::Eye::right, 0.064f).x == doctest::Approx(0.032f));
  // Head turned 90 degrees to the left (about +y): right axis becomes -z.
  head.orientation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::vec3 r = eye_position(head, config::Eye::right, 0.064f);
  CHECK(r.x == doctest::Approx(0.0f).epsilon(1e-5));
  CHECK(r.z == doctest::Approx(-0.032f));
}

// A straight bar from in front of the front wall to in front of the left wall. For
// both eyes and several heads, the bar point whose image reaches the shared vertical
// edge is mapped by the front screen's matrices to its left edge and by the left
// screen's matrices to its right edge, at the same height: the image is continuous.
TEST_CASE("a bar crossing the front-left corner is continuous at the seam") {
  const ScreenGeometry front = geometry(front_screen());
  const ScreenGeometry left = geometry(left_screen());
  const glm::vec3 a(0.4f, 1.0f, -1.0f);   // seen on the front wall
  const glm::vec3 b(-1.5f, 1.8f, -0.9f);  // seen on the left wall
  const glm::vec3 heads[] = {{0.0f, 1.7f, 0.0f}, {0.6f, 1.5f, 0.8f}, {-0.8f, 1.9f, -0.5f}};
  for (const glm::vec3& head_pos : heads) {
    for (config::Eye eye : {config::Eye::left, config::Eye::right}) {
      Pose head;
      head.position = head_pos;
      const glm::vec3 e = eye_position(head, eye, 0.065f);
      const auto vf = off_axis(front, e);
      const auto vl = off_axis(left, e);
      REQUIRE(vf.has_value());
      REQUIRE(vl.has_value());
      // Bisect for the bar parameter whose front-screen image reaches u = 0.
      float lo = 0.0f, hi = 1.0f;
      REQUIRE(project_uv(*vf, a).x > 0.0f);
      REQUIRE(project_uv(*vf, b).x < 0.0f);
      for (int i = 0; i < 60; ++i) {
        const float mid = 0.5f * (lo + hi);
        (project_uv(*vf, a + (b - a) * mid).x > 0.0f ? lo : hi) = mid;
      }
      const glm::vec3 p = a + (b - a) * lo;
      const glm::vec2 on_front = project_uv(*vf, p);
      const glm::vec2 on_left = project_uv(*vl, p);
      CAPTURE(head_pos.x);
      CHECK(on_left.x == doctest::Approx(1.0f).epsilon(1e-4));
      const glm::vec3 seam_front = screen_point(front, on_front);
      const glm::vec3 seam_left = screen_point(left, on_left);
      CHECK(glm::length(seam_front - seam_left) < 1e-4f);
      CHECK(seam_front.y > 0.0f);
      CHECK(seam_front.y < front.height_m);
    }
  }
}

}  // namespace imc::render
