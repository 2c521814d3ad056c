#include "viewer/viewer_window.h"

#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <glm/glm.hpp>

#include "base/det_math.h"
#include "render/camera.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "view/live_view.h"

namespace imc::viewer {

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

void FreeCamera::move(float forward, float right, float up, float turn_deg, float tilt_deg) {
  yaw_deg += turn_deg;
  pitch_deg = std::clamp(pitch_deg + tilt_deg, -89.0f, 89.0f);
  const double yaw = static_cast<double>(yaw_deg) * kPi / 180.0;
  const float s = static_cast<float>(base::det::sin(yaw));
  const float c = static_cast<float>(base::det::cos(yaw));
  // Level forward (-z at yaw 0) and right (+x at yaw 0).
  x += -s * forward + c * right;
  z += -c * forward - s * right;
  y += up;
}

void FreeCamera::direction(float& dx, float& dy, float& dz) const {
  const double yaw = static_cast<double>(yaw_deg) * kPi / 180.0;
  const double pitch = static_cast<double>(pitch_deg) * kPi / 180.0;
  const double cp = base::det::cos(pitch);
  dx = static_cast<float>(-base::det::sin(yaw) * cp);
  dy = static_cast<float>(base::det::sin(pitch));
  dz = static_cast<float>(-base::det::cos(yaw) * cp);
}

struct ViewerWindow::Impl {
  ViewerOptions options;
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<view::SceneDrawer> drawer;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_frame = start;
  double mouse_x = 0.0, mouse_y = 0.0;
  bool dragging = false;

  void steer(float dt) {
    GLFWwindow* w = context->window();
    const auto down = [w](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
    const float speed = (down(GLFW_KEY_LEFT_SHIFT) ? 4.0f : 1.2f) * dt;  // m/s
    const float turn = 90.0f * dt;                                       // deg/s
    float forward = 0, right = 0, up = 0, yaw = 0, pitch = 0;
    if (down(GLFW_KEY_W)) forward += speed;
    if (down(GLFW_KEY_S)) forward -= speed;
    if (down(GLFW_KEY_D)) right += speed;
    if (down(GLFW_KEY_A)) right -= speed;
    if (down(GLFW_KEY_E)) up += speed;
    if (down(GLFW_KEY_Q)) up -= speed;
    if (down(GLFW_KEY_LEFT)) yaw += turn;
    if (down(GLFW_KEY_RIGHT)) yaw -= turn;
    if (down(GLFW_KEY_UP)) pitch += turn;
    if (down(GLFW_KEY_DOWN)) pitch -= turn;
    double mx = 0, my = 0;
    glfwGetCursorPos(w, &mx, &my);
    const bool pressed = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    if (pressed && dragging) {
      yaw -= static_cast<float>(mx - mouse_x) * 0.2f;
      pitch -= static_cast<float>(my - mouse_y) * 0.2f;
    }
    dragging = pressed;
    mouse_x = mx;
    mouse_y = my;
    options.camera.move(forward, right, up, yaw, pitch);
  }
};

ViewerWindow::ViewerWindow(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ViewerWindow::~ViewerWindow() = default;

const FreeCamera& ViewerWindow::camera() const {
  return impl_->options.camera;
}

base::Result<std::unique_ptr<ViewerWindow>> ViewerWindow::create(const config::Config& config,
                                                                 const ViewerOptions& o) {
  auto impl = std::make_unique<Impl>();
  impl->options = o;
  render::WindowOptions w;
  w.visible = o.visible;
  w.decorated = true;
  w.title = "IMC viewer";
  w.width = o.width;
  w.height = o.height;
  auto ctx = render::GlContext::create(w);
  if (!ctx) return std::move(ctx).error().within("imc-viewer window");
  impl->context = std::move(ctx.value());
  auto d = view::SceneDrawer::create(config);
  if (!d) return std::move(d).error().within("imc-viewer window");
  impl->drawer = std::move(d.value());
  spdlog::info("imc-viewer: window {}x{}, {} / {}", o.width, o.height, impl->context->version(),
               impl->context->renderer());
  return std::unique_ptr<ViewerWindow>(new ViewerWindow(std::move(impl)));
}

void ViewerWindow::draw(const replica::Scene& scene) {
  Impl& m = *impl_;
  const auto now = std::chrono::steady_clock::now();
  const float dt = std::min(0.1f, std::chrono::duration<float>(now - m.last_frame).count());
  m.last_frame = now;
  m.steer(dt);
  const FreeCamera& cam = m.options.camera;
  render::ViewState view;
  view.head.position = {cam.x, cam.y, cam.z};
  m.context->make_current();
  const auto now_ms = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now - m.start).count());
  render::FrameInput f = m.drawer->prepare(scene, view, now_ms);
  float dx = 0, dy = 0, dz = 0;
  cam.direction(dx, dy, dz);
  const glm::vec3 eye{cam.x, cam.y, cam.z};
  m.context->bind_window_framebuffer();
  f.view_projection = render::look_at_camera(
      eye, eye + glm::vec3{dx, dy, dz}, 60.0f,
      static_cast<float>(m.options.width) / static_cast<float>(m.options.height));
  f.eye = eye;
  m.drawer->renderer().draw(f);
}

void ViewerWindow::applied(const replica::Scene& scene) {
  const auto& g = scene.state().gallery;
  if (g.empty() || g.front().seq != scene.last_seq()) return;
  impl_->context->make_current();
  impl_->drawer->on_applied(scene);
}

bool ViewerWindow::show(const replica::Scene& scene, bool last) {
  draw(scene);
  if (last && !impl_->options.screenshot.empty()) {
    const render::Image img = view::read_window_pixels(impl_->options.width, impl_->options.height);
    final_status_ = render::write_png(img, impl_->options.screenshot);
    if (final_status_) spdlog::info("imc-viewer: screenshot {}", impl_->options.screenshot);
  }
  impl_->context->swap_buffers();
  impl_->context->poll_events();
  return !last && !impl_->context->should_close();
}

}  // namespace imc::viewer
