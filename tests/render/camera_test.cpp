// Perspective cameras for the non-DAVE views: the target lands in the image centre,
// the head camera looks along the head's -z, a framed box fits the image.
#include "render/camera.h"

#include <doctest/doctest.h>
#include <glm/gtc/quaternion.hpp>

namespace imc::render {
namespace {
glm::vec3 ndc(const ViewProjection& vp, glm::vec3 p) {
  const glm::vec4 c = vp.view_projection() * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}
}  // namespace

TEST_CASE("look_at puts the target in the image centre, also looking straight down") {
  const ViewProjection a = look_at_camera({1, 2, 3}, {0, 1, 0}, 60.0f, 4.0f / 3.0f);
  CHECK(ndc(a, {0, 1, 0}).x == doctest::Approx(0.0f).epsilon(1e-5));
  CHECK(ndc(a, {0, 1, 0}).y == doctest::Approx(0.0f).epsilon(1e-5));
  const ViewProjection down = look_at_camera({0, 5, 0}, {0, 0, 0}, 60.0f, 1.0f);
  CHECK(std::isfinite(ndc(down, {0, 0, 0}).x));
  CHECK(ndc(down, {0, 0, 0}).x == doctest::Approx(0.0f).epsilon(1e-5));
}

TEST_CASE("the head camera looks along the head's -z") {
  Pose head;
  head.position = {0.0f, 1.7f, 0.0f};
  head.orientation =
      glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));  // turned left: looks along -x
  const ViewProjection vp = head_camera(head, 60.0f, 1.0f);
  const glm::vec3 ahead = ndc(vp, {-2.0f, 1.7f, 0.0f});
  CHECK(ahead.x == doctest::Approx(0.0f).epsilon(1e-5));
  CHECK(ahead.z < 1.0f);
  // A point to the head's right (-z after the turn) appears right of centre.
  CHECK(ndc(vp, {-2.0f, 1.7f, -0.5f}).x > 0.1f);
}

TEST_CASE("a framed box lies inside the image") {
  const Framing f = frame_box({-1, 0, -2}, {1, 3, 2}, 35.0f, 1.0f);
  for (float x : {-1.0f, 1.0f})
    for (float y : {0.0f, 3.0f})
      for (float z : {-2.0f, 2.0f}) {
        const glm::vec3 p = ndc(f.view_projection, {x, y, z});
        CHECK(std::abs(p.x) < 1.0f);
        CHECK(std::abs(p.y) < 1.0f);
      }
}

}  // namespace imc::render
