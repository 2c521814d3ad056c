// Ordinary perspective cameras, for the views that are not DAVE screens: the master's
// user view (from the tracked head) and camera view, the tracking simulator's overview,
// and mesh thumbnails. Pure math, no GL. Not on the replicated path.
#pragma once

#include <glm/glm.hpp>

#include "render/off_axis.h"
#include "render/view_state.h"

namespace imc::render {

// Looking from `eye` at `target` (+y up, or +z when looking straight down/up).
ViewProjection look_at_camera(glm::vec3 eye, glm::vec3 target, float fov_y_deg, float aspect,
                              float near_m = 0.05f, float far_m = 200.0f);

// Looking from the head along its orientation (-z of the pose).
ViewProjection head_camera(const Pose& head, float fov_y_deg, float aspect, float near_m = 0.05f,
                           float far_m = 200.0f);

// A three-quarter view from the front-right-above that frames the box [lo, hi].
struct Framing {
  glm::vec3 eye{0.0f};
  ViewProjection view_projection;
};
Framing frame_box(glm::vec3 lo, glm::vec3 hi, float fov_y_deg, float aspect);

}  // namespace imc::render
