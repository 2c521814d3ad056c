// Off-axis (generalised perspective, Kooima 2008) projection of one DAVE screen seen
// from one eye: the view and projection matrices that make the eight images join into
// one world from the tracked head position. Pure math on plain values, no GL, no
// threads. Not on the replicated path.
#pragma once

#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "base/error.h"
#include "config/config.h"
#include "render/view_state.h"

namespace imc::render {

// A screen rectangle in room coordinates with its orthonormal frame.
struct ScreenGeometry {
  std::string name;
  glm::vec3 lower_left{0.0f};
  glm::vec3 lower_right{0.0f};
  glm::vec3 upper_left{0.0f};
  glm::vec3 right{1.0f, 0.0f, 0.0f};   // unit, lower_left -> lower_right
  glm::vec3 up{0.0f, 1.0f, 0.0f};      // unit, lower_left -> upper_left
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  // unit, towards the viewer (inside the room)
  float width_m = 0.0f;
  float height_m = 0.0f;
  int width_px = 0;
  int height_px = 0;
};

// Validates the three corners (non-degenerate, edges at right angles within 1e-3) and
// the resolution; errors name the screen ("screen 'front': degenerate corners ...").
base::Result<ScreenGeometry> screen_from_config(const config::Screen& screen);

// The eye's position: half the eye separation along the head's right axis
// (orientation * +x), left eye to the left.
glm::vec3 eye_position(const Pose& head, config::Eye eye, float eye_separation_m);

struct ViewProjection {
  glm::mat4 view{1.0f};        // room -> eye coordinates aligned with the screen
  glm::mat4 projection{1.0f};  // asymmetric frustum on the screen rectangle
  glm::mat4 view_projection() const { return projection * view; }
  // Frustum extents on the near plane, eye coordinates.
  float left = 0.0f, right = 0.0f, bottom = 0.0f, top = 0.0f, near_m = 0.0f, far_m = 0.0f;
};

// Kooima's generalised perspective projection. The eye must be in front of the
// screen (on its normal side); nullopt otherwise.
std::optional<ViewProjection> off_axis(const ScreenGeometry& screen, glm::vec3 eye,
                                       float near_m = 0.05f, float far_m = 200.0f);

// Where the ray from `eye` through `point` meets the screen plane, as (u, v) in
// [0,1]^2 across the rectangle (values outside: off the screen); nullopt when the ray
// is parallel to the plane or points away from it.
std::optional<glm::vec2> screen_uv(const ScreenGeometry& screen, glm::vec3 eye, glm::vec3 point);

// Room position of screen coordinates (u, v).
glm::vec3 screen_point(const ScreenGeometry& screen, glm::vec2 uv);

}  // namespace imc::render
