#include "render/camera.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace imc::render {

namespace {
ViewProjection from(const glm::mat4& view, float fov_y_deg, float aspect, float near_m,
                    float far_m) {
  ViewProjection vp;
  vp.view = view;
  vp.projection = glm::perspective(glm::radians(fov_y_deg), aspect, near_m, far_m);
  vp.top = near_m * std::tan(glm::radians(fov_y_deg) * 0.5f);
  vp.bottom = -vp.top;
  vp.right = vp.top * aspect;
  vp.left = -vp.right;
  vp.near_m = near_m;
  vp.far_m = far_m;
  return vp;
}
}  // namespace

ViewProjection look_at_camera(glm::vec3 eye, glm::vec3 target, float fov_y_deg, float aspect,
                              float near_m, float far_m) {
  const glm::vec3 dir = target - eye;
  const float len = glm::length(dir);
  const glm::vec3 up =
      len > 0.0f && std::fabs(dir.y / len) > 0.99f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
  return from(glm::lookAt(eye, target, up), fov_y_deg, aspect, near_m, far_m);
}

ViewProjection head_camera(const Pose& head, float fov_y_deg, float aspect, float near_m,
                           float far_m) {
  const glm::mat4 world_from_head =
      glm::translate(glm::mat4(1.0f), head.position) * glm::mat4_cast(head.orientation);
  return from(glm::inverse(world_from_head), fov_y_deg, aspect, near_m, far_m);
}

Framing frame_box(glm::vec3 lo, glm::vec3 hi, float fov_y_deg, float aspect) {
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  const float half_fov = glm::radians(fov_y_deg) * 0.5f * std::min(1.0f, aspect);
  const float distance = radius / std::sin(half_fov) * 1.05f;
  Framing f;
  f.eye = centre + glm::normalize(glm::vec3(0.6f, 0.5f, 0.8f)) * distance;
  f.view_projection =
      look_at_camera(f.eye, centre, fov_y_deg, aspect, distance * 0.02f, distance * 4.0f);
  return f;
}

}  // namespace imc::render
