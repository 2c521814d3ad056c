#include "render/off_axis.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace imc::render {

namespace {
glm::vec3 to_vec3(const config::Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}
}  // namespace

base::Result<ScreenGeometry> screen_from_config(const config::Screen& screen) {
  const auto bad = [&screen](std::string what) {
    return base::Error{
        base::ErrorKind::bad_value, "screen '" + screen.name + "'", {}, std::move(what)};
  };
  ScreenGeometry g;
  g.name = screen.name;
  g.lower_left = to_vec3(screen.lower_left);
  g.lower_right = to_vec3(screen.lower_right);
  g.upper_left = to_vec3(screen.upper_left);
  const glm::vec3 across = g.lower_right - g.lower_left;
  const glm::vec3 upward = g.upper_left - g.lower_left;
  g.width_m = glm::length(across);
  g.height_m = glm::length(upward);
  if (!(g.width_m > 1e-4f) || !(g.height_m > 1e-4f)) {
    return bad("degenerate corners (width " + std::to_string(g.width_m) + " m, height " +
               std::to_string(g.height_m) + " m)");
  }
  g.right = across / g.width_m;
  g.up = upward / g.height_m;
  const float skew = glm::dot(g.right, g.up);
  if (std::fabs(skew) > 1e-3f) {
    return bad("edges are not at right angles (cos " + std::to_string(skew) + ")");
  }
  g.normal = glm::normalize(glm::cross(g.right, g.up));
  if (screen.width_px <= 0 || screen.height_px <= 0) {
    return bad("resolution " + std::to_string(screen.width_px) + "x" +
               std::to_string(screen.height_px) + " is not positive");
  }
  g.width_px = screen.width_px;
  g.height_px = screen.height_px;
  return g;
}

glm::vec3 eye_position(const Pose& head, config::Eye eye, float eye_separation_m) {
  const glm::vec3 right_axis = head.orientation * glm::vec3(1.0f, 0.0f, 0.0f);
  const float side = eye == config::Eye::left ? -0.5f : 0.5f;
  return head.position + right_axis * (side * eye_separation_m);
}

std::optional<ViewProjection> off_axis(const ScreenGeometry& s, glm::vec3 eye, float near_m,
                                       float far_m) {
  const glm::vec3 va = s.lower_left - eye;
  const glm::vec3 vb = s.lower_right - eye;
  const glm::vec3 vc = s.upper_left - eye;
  const float distance = -glm::dot(va, s.normal);  // eye to screen plane
  if (!(distance > 1e-5f) || !(near_m > 0.0f) || !(far_m > near_m)) return std::nullopt;
  ViewProjection vp;
  const float scale = near_m / distance;
  vp.left = glm::dot(s.right, va) * scale;
  vp.right = glm::dot(s.right, vb) * scale;
  vp.bottom = glm::dot(s.up, va) * scale;
  vp.top = glm::dot(s.up, vc) * scale;
  vp.near_m = near_m;
  vp.far_m = far_m;
  vp.projection = glm::frustum(vp.left, vp.right, vp.bottom, vp.top, near_m, far_m);
  glm::mat4 rotation(1.0f);  // rows: right, up, normal (room -> screen-aligned)
  for (int c = 0; c < 3; ++c) {
    rotation[c][0] = s.right[c];
    rotation[c][1] = s.up[c];
    rotation[c][2] = s.normal[c];
  }
  vp.view = rotation * glm::translate(glm::mat4(1.0f), -eye);
  return vp;
}

std::optional<glm::vec2> screen_uv(const ScreenGeometry& s, glm::vec3 eye, glm::vec3 point) {
  const glm::vec3 dir = point - eye;
  const float denom = glm::dot(dir, s.normal);
  if (std::fabs(denom) < 1e-9f) return std::nullopt;
  const float t = glm::dot(s.lower_left - eye, s.normal) / denom;
  if (!(t > 0.0f)) return std::nullopt;
  const glm::vec3 hit = eye + dir * t - s.lower_left;
  return glm::vec2(glm::dot(hit, s.right) / s.width_m, glm::dot(hit, s.up) / s.height_m);
}

glm::vec3 screen_point(const ScreenGeometry& s, glm::vec2 uv) {
  return s.lower_left + s.right * (uv.x * s.width_m) + s.up * (uv.y * s.height_m);
}

}  // namespace imc::render
