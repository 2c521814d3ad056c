#include "render/tracksim_view.h"

#include <glm/gtc/matrix_transform.hpp>

#include "render/camera.h"

namespace imc::render {

namespace {
void line(Lines& out, glm::vec3 a, glm::vec3 b, glm::vec4 c) {
  out.push_back({a, {0, 1, 0}, c, {}});
  out.push_back({b, {0, 1, 0}, c, {}});
}

glm::mat4 pose_matrix(const Pose& p) {
  return glm::translate(glm::mat4(1.0f), p.position) * glm::mat4_cast(p.orientation);
}
}  // namespace

TrackSimView::TrackSimView(const std::vector<ScreenGeometry>& screens) {
  walls_ = std::make_unique<GpuBatch>();
  grid_ = std::make_unique<GpuBatch>();
  glasses_ = std::make_unique<GpuBatch>();
  joystick_ = std::make_unique<GpuBatch>();
  ray_ = std::make_unique<GpuBatch>();
  Lines walls;
  for (const ScreenGeometry& s : screens) {
    const glm::vec3 a = s.lower_left, b = s.lower_right, c = s.upper_left, d = b + (c - a);
    const glm::vec4 col(0.85f, 0.85f, 0.85f, 1.0f);
    line(walls, a, b, col);
    line(walls, b, d, col);
    line(walls, d, c, col);
    line(walls, c, a, col);
  }
  walls_->upload(walls, Primitive::lines);
  Lines grid;
  for (int i = -5; i <= 5; ++i) {
    const float t = 0.33f * float(i);
    line(grid, {t, 0.001f, -1.65f}, {t, 0.001f, 1.65f}, {0.4f, 0.4f, 0.45f, 1.0f});
    line(grid, {-1.65f, 0.001f, t}, {1.65f, 0.001f, t}, {0.4f, 0.4f, 0.45f, 1.0f});
  }
  grid_->upload(grid, Primitive::lines);
  Triangles g;  // glasses: a bar with two lenses, looking along -z
  add_box(g, glm::scale(glm::mat4(1.0f), {0.16f, 0.05f, 0.03f}), kGlassesColor);
  for (float x : {-0.035f, 0.035f}) {
    add_box(g,
            glm::scale(glm::translate(glm::mat4(1.0f), {x, 0.0f, -0.02f}), {0.05f, 0.04f, 0.01f}),
            {0.05f, 0.05f, 0.05f, 1.0f});
  }
  glasses_->upload(g, Primitive::triangles);
  Triangles j;  // joystick: a handle along -z with a white tip
  add_box(j, glm::scale(glm::mat4(1.0f), {0.04f, 0.04f, 0.16f}), glm::vec4(1.0f));
  add_sphere(j, glm::scale(glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, -0.09f}), glm::vec3(0.04f)),
             glm::vec4(1.0f));
  joystick_->upload(j, Primitive::triangles);
  Lines ray;
  line(ray, {0, 0, 0}, {0, 0, -1}, {1.0f, 1.0f, 0.3f, 1.0f});
  ray_->upload(ray, Primitive::lines);
}

std::vector<Overlay> TrackSimView::overlays(const TrackSimState& s) const {
  std::vector<Overlay> out;
  out.push_back({walls_.get(), glm::mat4(1.0f), glm::vec4(1.0f), false});
  out.push_back({grid_.get(), glm::mat4(1.0f), glm::vec4(1.0f), false});
  out.push_back({glasses_.get(), pose_matrix(s.glasses), glm::vec4(1.0f), true});
  const float t = glm::clamp(s.trigger, 0.0f, 1.0f);
  const glm::vec4 joy = glm::mix(kJoystickColor, glm::vec4(1.0f, 0.55f, 0.1f, 1.0f), t);
  out.push_back({joystick_.get(), pose_matrix(s.joystick), joy, true});
  // The cursor ray from the glasses through the joystick, 4 m long.
  const glm::vec3 from = s.glasses.position, to = s.joystick.position;
  const glm::vec3 dir = to - from;
  if (glm::length(dir) > 1e-4f) {
    const glm::vec3 z = -glm::normalize(dir) * 4.0f;  // the batch runs along -z
    const glm::vec3 helper = std::abs(z.y) < 3.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 x = glm::normalize(glm::cross(helper, z)), y = glm::normalize(glm::cross(z, x));
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(x, 0);
    m[1] = glm::vec4(y, 0);
    m[2] = glm::vec4(z, 0);
    m[3] = glm::vec4(from, 1);
    out.push_back({ray_.get(), m, glm::vec4(1.0f), false});
  }
  return out;
}

FrameInput TrackSimView::overview(const TrackSimState& s, float aspect) const {
  FrameInput f;
  f.eye = {2.6f, 3.4f, 4.2f};
  f.view_projection = look_at_camera(f.eye, {0.0f, 0.9f, 0.0f}, 50.0f, aspect);
  f.options.draw_environment = false;
  f.options.draw_shadows = false;
  f.overlays = overlays(s);
  return f;
}

FrameInput TrackSimView::glasses_view(const TrackSimState& s, float aspect) const {
  FrameInput f;
  f.eye = s.glasses.position;
  f.view_projection = head_camera(s.glasses, 70.0f, aspect);
  f.options.draw_environment = false;
  f.options.draw_shadows = false;
  std::vector<Overlay> all = overlays(s);
  all.erase(all.begin() + 2);  // not the glasses themselves
  f.overlays = std::move(all);
  return f;
}

}  // namespace imc::render
