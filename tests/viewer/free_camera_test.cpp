#include <doctest/doctest.h>

#include "viewer/viewer_window.h"

using imc::viewer::FreeCamera;

TEST_CASE("the free camera: starts before the front screen, moves along its heading") {
  FreeCamera c;
  CHECK(c.z == doctest::Approx(3.2f));
  float dx = 0, dy = 0, dz = 0;
  c.pitch_deg = 0.0f;
  c.direction(dx, dy, dz);
  CHECK(dx == doctest::Approx(0.0f));
  CHECK(dy == doctest::Approx(0.0f));
  CHECK(dz == doctest::Approx(-1.0f));  // looking at the front screen
  c.move(1.0f, 0.0f, 0.0f, 0.0f, 0.0f);
  CHECK(c.z == doctest::Approx(2.2f));
  c.move(0.0f, 0.5f, 0.25f, 0.0f, 0.0f);  // right is +x, up is +y
  CHECK(c.x == doctest::Approx(0.5f));
  CHECK(c.y == doctest::Approx(1.85f));
  c.move(1.0f, 0.0f, 0.0f, 90.0f, 0.0f);  // turned left: forward is -x
  CHECK(c.x == doctest::Approx(-0.5f));
  CHECK(c.z == doctest::Approx(2.2f));
  c.move(0.0f, 0.0f, 0.0f, 0.0f, 200.0f);  // the tilt stops short of straight up
  CHECK(c.pitch_deg == doctest::Approx(89.0f));
  c.direction(dx, dy, dz);
  CHECK(dy == doctest::Approx(0.99985f).epsilon(1e-4));
}
