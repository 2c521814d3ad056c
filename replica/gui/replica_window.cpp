#include "replica/gui/replica_window.h"

#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "render/gl_context.h"
#include "render/image.h"
#include "render/off_axis.h"
#include "render/view_layout.h"
#include "view/live_view.h"

namespace imc::replica::gui {

struct ReplicaWindow::Impl {
  ReplicaWindowOptions options;
  render::ScreenGeometry screen;
  float eye_separation_m = 0.065f;
  int width = 0, height = 0;
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<view::SceneDrawer> drawer;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  bool warned_eye = false;
  std::string image_error;  // the last info screen image error logged
};

ReplicaWindow::ReplicaWindow(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ReplicaWindow::~ReplicaWindow() = default;

base::Result<std::unique_ptr<ReplicaWindow>> ReplicaWindow::create(const config::Config& config,
                                                                   const ReplicaWindowOptions& o) {
  const std::string name = render::view_name(o.screen, o.eye);
  auto view = render::named_view(config, name);
  if (!view) return std::move(view).error();
  auto impl = std::make_unique<Impl>();
  impl->options = o;
  impl->screen = view->screen;
  impl->eye_separation_m = static_cast<float>(config.eye_separation_m);
  render::WindowOptions w;
  w.visible = true;
  w.decorated = false;
  w.title = "IMC " + name;
  bool placed = false;
  for (const render::WindowPlacement& p : render::full_layout(config, o.scale, o.eight_views)) {
    // Without eight views the right eye shares its left eye's place (one image per screen).
    if (p.screen == o.screen && (p.eye == o.eye || !o.eight_views)) {
      w.x = p.x, w.y = p.y, w.width = p.width, w.height = p.height;
      placed = true;
      break;
    }
  }
  if (!placed) {
    return base::Error{
        base::ErrorKind::bad_value, "view '" + name + "'", {}, "not in the window layout"};
  }
  auto ctx = render::GlContext::create(w);
  if (!ctx) return std::move(ctx).error().within("window " + name);
  impl->context = std::move(ctx.value());
  impl->width = w.width;
  impl->height = w.height;
  auto d = view::SceneDrawer::create(config);
  if (!d) return std::move(d).error().within("window " + name);
  impl->drawer = std::move(d.value());
  // Where the window system put it (scripts/launch full's test reads this line).
  int x = 0, y = 0, fw = 0, fh = 0;
  glfwGetWindowPos(impl->context->window(), &x, &y);
  glfwGetWindowSize(impl->context->window(), &fw, &fh);
  spdlog::info("imc-replica {}: window {}x{} at ({}, {}), {} / {}", name, fw, fh, x, y,
               impl->context->version(), impl->context->renderer());
  return std::unique_ptr<ReplicaWindow>(new ReplicaWindow(std::move(impl)));
}

void ReplicaWindow::draw(const Scene& scene, const protocol::SyncBuffer* sync) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  render::ViewState view;
  if (sync != nullptr) {
    view = view::view_from_sync(*sync);
  } else {
    view.head.position = {0.0f, 1.7f, 0.3f};  // the master's default glasses until a pose arrives
  }
  m.context->make_current();
  const auto now_ms = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(t0 - m.start).count());
  render::FrameInput f = m.drawer->prepare(scene, view, now_ms);
  const glm::vec3 eye = render::eye_position(view.head, m.options.eye, m.eye_separation_m);
  m.context->bind_window_framebuffer();
  if (auto vp = render::off_axis(m.screen, eye)) {
    f.view_projection = *vp;
    f.eye = eye;
    m.drawer->renderer().draw(f);
  } else if (!m.warned_eye) {
    m.warned_eye = true;
    spdlog::warn("imc-replica: the eye is behind screen '{}'; nothing drawn", m.screen.name);
  }
  const std::string& image_error = m.drawer->stats().info_image_error;
  if (image_error != m.image_error && !image_error.empty())
    spdlog::warn("imc-replica {}: info screen image not drawn: {}",
                 render::view_name(m.options.screen, m.options.eye), image_error);
  m.image_error = image_error;
  const auto& ms = m.drawer->stats().mesh;
  stats_.mesh_rebuilds += ms.rebuilt ? 1 : 0;
  stats_.faces_changed += ms.faces_changed;
}

void ReplicaWindow::applied(const Scene& scene) {
  const auto& g = scene.state().gallery;
  if (g.empty() || g.front().seq != scene.last_seq()) return;  // the common case: no GL call
  impl_->context->make_current();
  const bool had = impl_->drawer->thumbnails().count(g.front().seq) != 0;
  impl_->drawer->on_applied(scene);
  if (!had && impl_->drawer->thumbnails().count(g.front().seq) != 0) {
    spdlog::info("imc-replica {}: gallery thumbnail of '{}' (seq {})",
                 render::view_name(impl_->options.screen, impl_->options.eye), g.front().name,
                 g.front().seq);
  }
}

bool ReplicaWindow::frame(const Scene& scene, const protocol::SyncBuffer* sync) {
  // Timed through the swap: a software renderer rasterises when the frame is presented.
  const auto t0 = std::chrono::steady_clock::now();
  draw(scene, sync);
  impl_->context->swap_buffers();
  const double dt =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.frames;
  stats_.total_frame_ms += dt;
  stats_.max_frame_ms = std::max(stats_.max_frame_ms, dt);
  impl_->context->poll_events();
  return !impl_->context->should_close();
}

std::string describe(const ReplicaWindowStats& s) {
  char text[200];
  std::snprintf(text, sizeof text,
                "%llu frames, mean %.2f ms, max %.2f ms per frame; %llu mesh rebuilds, %llu faces "
                "changed",
                static_cast<unsigned long long>(s.frames),
                s.frames ? s.total_frame_ms / double(s.frames) : 0.0, s.max_frame_ms,
                static_cast<unsigned long long>(s.mesh_rebuilds),
                static_cast<unsigned long long>(s.faces_changed));
  return text;
}

bool ReplicaWindow::show(const Scene& scene, const protocol::SyncBuffer* sync, bool last) {
  if (!last) return frame(scene, sync);
  final_status_ = finish(scene, sync);
  return false;
}

base::Status ReplicaWindow::finish(const Scene& scene, const protocol::SyncBuffer* sync) {
  draw(scene, sync);
  base::Status written = base::Ok{};
  if (!impl_->options.screenshot.empty()) {
    const render::Image img = view::read_window_pixels(impl_->width, impl_->height);
    written = render::write_png(img, impl_->options.screenshot);
    if (written) spdlog::info("imc-replica: screenshot {}", impl_->options.screenshot);
  }
  impl_->context->swap_buffers();
  return written;
}

}  // namespace imc::replica::gui
