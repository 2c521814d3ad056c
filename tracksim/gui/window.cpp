// imc-tracksim --window (tracksim/gui/window.h): the GLFW loop, the key map,
// the two views side by side and the tracking server on its own thread. Compiled
// only when the build has render/ (tracksim/gui/CMakeLists.txt).
#include "tracksim/gui/window.h"

// epoxy/gl.h before anything that may include GL/gl.h (GLFW does).
#include <epoxy/gl.h>

// epoxy must come before GLFW so GLFW does not pull in the system GL header.
#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "protocol/net/clock.h"
#include "protocol/net/tracking_server.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/off_axis.h"
#include "render/tracksim_view.h"
#include "render/view_renderer.h"
#include "tracksim/drive.h"

namespace imc::tracksim::gui {

namespace {

constexpr int kStepHz = 100;  // the drive's fixed step (10 ms); recordings use it too
constexpr double kFrameS = 1.0 / 60.0;
// A stall longer than this (the first frame compiling shaders, a window being dragged)
// pauses the drive and the recording's clock: the keys read after it are not applied
// to the time it took.
constexpr std::uint64_t kMaxCatchUpSteps = 10;

int fail(int code, const std::string& why) {
  std::fprintf(stderr, "imc-tracksim: --window: %s\n", why.c_str());
  return code;
}

DriveKeys read_keys(GLFWwindow* w) {
  auto down = [w](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
  DriveKeys k;
  k.forward = down(GLFW_KEY_W);
  k.back = down(GLFW_KEY_S);
  k.left = down(GLFW_KEY_A);
  k.right = down(GLFW_KEY_D);
  k.up = down(GLFW_KEY_E);
  k.down = down(GLFW_KEY_Q);
  k.turn_left = down(GLFW_KEY_LEFT);
  k.turn_right = down(GLFW_KEY_RIGHT);
  k.look_up = down(GLFW_KEY_UP);
  k.look_down = down(GLFW_KEY_DOWN);
  k.wand_forward = down(GLFW_KEY_I);
  k.wand_back = down(GLFW_KEY_K);
  k.wand_left = down(GLFW_KEY_J);
  k.wand_right = down(GLFW_KEY_L);
  k.wand_up = down(GLFW_KEY_O);
  k.wand_down = down(GLFW_KEY_U);
  k.fast = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
  k.slow = down(GLFW_KEY_LEFT_CONTROL) || down(GLFW_KEY_RIGHT_CONTROL);
  // The real joystick's buttons are numbered 1 trigger, 2 pull out, 3 cursor up,
  // 4 push in, 5 cursor down (DESIGN.md §6); Space is the trigger too.
  k.trigger = down(GLFW_KEY_1) || down(GLFW_KEY_SPACE);
  k.pull_out = down(GLFW_KEY_2);
  k.cursor_up = down(GLFW_KEY_3);
  k.push_in = down(GLFW_KEY_4);
  k.cursor_down = down(GLFW_KEY_5);
  k.reset = down(GLFW_KEY_BACKSPACE) || down(GLFW_KEY_HOME);
  return k;
}

render::Pose to_render(const protocol::TrackedPose& p) {
  render::Pose out;
  out.position = {static_cast<float>(p.position[0]), static_cast<float>(p.position[1]),
                  static_cast<float>(p.position[2])};
  out.orientation = glm::quat(static_cast<float>(p.rotation[0]), static_cast<float>(p.rotation[1]),
                              static_cast<float>(p.rotation[2]), static_cast<float>(p.rotation[3]));
  return out;
}

// The window's back buffer, top row first.
render::Image read_window(GLFWwindow* w) {
  int width = 0, height = 0;
  glfwGetFramebufferSize(w, &width, &height);
  render::Image flipped(width, height), image(width, height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, flipped.rgba.data());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(&flipped.rgba[static_cast<std::size_t>(height - 1 - y) * row], row,
                &image.rgba[static_cast<std::size_t>(y) * row]);
  return image;
}

std::string title_of(const protocol::TrackingFrame& f, double recorded_s, bool recording, bool full,
                     std::uint16_t port) {
  char text[512];
  const auto& g = f.glasses ? f.glasses->position : std::array<double, 3>{0, 0, 0};
  const protocol::JoystickButtons b = f.buttons.value_or(protocol::JoystickButtons{});
  std::snprintf(
      text, sizeof text, "imc-tracksim :%u  glasses %.2f %.2f %.2f  trigger %.2f%s%s%s%s%s",
      static_cast<unsigned>(port), g[0], g[1], g[2], b.trigger, b.pull_out ? " PULL_OUT" : "",
      b.push_in ? " PUSH_IN" : "", b.cursor_up ? " CURSOR_UP" : "",
      b.cursor_down ? " CURSOR_DOWN" : "", recording ? (full ? "  recording FULL" : "  rec") : "");
  std::string out = text;
  if (recording) {
    std::snprintf(text, sizeof text, " %.1f s", recorded_s);
    out += text;
  }
  return out;
}

// The key help line of the log.
constexpr const char* kKeyHelp =
    "WASD walk, E/Q up/down, arrows turn and look, IJKL/O/U move the joystick, Shift faster, "
    "Ctrl slower, Space/1 trigger, 2 pull out, 3 cursor up, 4 push in, 5 cursor down, "
    "Backspace reset, F12 screenshot, Esc quit";

// The screens of the configuration as the room draws them (a bad one is logged, not drawn).
std::vector<render::ScreenGeometry> drawn_screens(const config::Config& config) {
  std::vector<render::ScreenGeometry> screens;
  for (const config::Screen& s : config.screens) {
    auto g = render::screen_from_config(s);
    if (g)
      screens.push_back(g.value());
    else
      spdlog::warn("imc-tracksim: {}; not drawn", g.error().message());
  }
  return screens;
}

// One --window session: the tracking server on its own io_context thread answering with
// the published frame (or the playback), and the window's loop on the caller's thread.
class WindowSession {
 public:
  WindowSession(const WindowRun& run, render::GlContext& gl, render::ViewRenderer& renderer,
                const render::TrackSimView& view)
      : run_(run),
        gl_(gl),
        renderer_(renderer),
        view_(view),
        recorder_(kStepHz, static_cast<int>(std::lround(run.record_interval_s * kStepHz))),
        server_(io_, clock_, frame_source()),
        signals_(io_, SIGINT, SIGTERM) {
    published_.frame = drive_frame(state_);
    shown_frame_ = published_.frame;
  }

  // Listens, prints the line scripts wait on, and starts the server's thread.
  base::Status start_server() {
    if (auto started = server_.start(run_.bind, run_.port); !started) return started;
    std::printf("imc-tracksim: listening on %s:%u\n", run_.bind.c_str(),
                static_cast<unsigned>(server_.port()));
    std::fflush(stdout);
    signals_.async_wait([this](const boost::system::error_code& ec, int) {
      if (!ec) stop_ = true;
    });
    io_thread_ = std::thread([this] { io_.run(); });
    if (run_.playback)
      spdlog::info("imc-tracksim: --window plays {} (keys: Esc quits, F12 screenshot)",
                   run_.playback_name);
    else
      spdlog::info("imc-tracksim: --window keys: {}", kKeyHelp);
    return base::Ok{};
  }

  // The window's loop until it closes, Esc, a signal or exit_after_s; then the last
  // screenshot. 0, or 1 when that screenshot failed.
  int loop() {
    bool f12_was_down = false;
    if (recording()) recorder_.add(0, state_);
    const auto t0 = std::chrono::steady_clock::now();
    auto next_frame = t0;
    double next_title_s = 0.0;
    while (true) {
      gl_.poll_events();
      if (gl_.should_close() || stop_ || glfwGetKey(gl_.window(), GLFW_KEY_ESCAPE) == GLFW_PRESS)
        break;
      const double now =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (run_.exit_after_s > 0.0 && now >= run_.exit_after_s) break;
      advance(now);
      if (now >= next_title_s) {
        glfwSetWindowTitle(gl_.window(), title_of(shown_frame_, recorder_.recorded_s(), recording(),
                                                  recorder_.full(), server_.port())
                                             .c_str());
        next_title_s = now + 0.25;
      }
      draw();
      const bool f12 = glfwGetKey(gl_.window(), GLFW_KEY_F12) == GLFW_PRESS;
      if (f12 && !f12_was_down && !run_.screenshot_path.empty()) (void)screenshot();
      f12_was_down = f12;
      gl_.swap_buffers();
      next_frame += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(kFrameS));
      const auto after = std::chrono::steady_clock::now();
      if (next_frame > after)
        std::this_thread::sleep_until(next_frame);
      else
        next_frame = after;  // late: do not try to catch up frames
    }
    if (run_.screenshot_path.empty()) return 0;
    draw();
    return screenshot() ? 0 : 1;
  }

  // Logs the server's counters, closes it and joins its thread.
  void stop_server() {
    boost::asio::post(io_, [this] {
      spdlog::info("imc-tracksim: window closed: {} requests, {} replies, {} skipped, {} bad",
                   server_.stats().requests, server_.stats().replies, server_.stats().skipped,
                   server_.stats().bad_requests);
      signals_.cancel();
      server_.close();
      work_.reset();
      io_.stop();
    });
    if (io_thread_.joinable()) io_thread_.join();
  }

  const ScriptRecorder& recorder() const { return recorder_; }

 private:
  bool recording() const { return !run_.record_script_path.empty(); }

  protocol::net::FrameSource frame_source() {
    if (run_.playback) return run_.playback;
    return [this](double) {
      std::lock_guard lock(mutex_);
      return published_;
    };
  }

  // The frame shown (and served) at `now`: the playback's, or the drive's after its due
  // steps with the keys held now (recorded as they are taken).
  void advance(double now) {
    if (run_.playback) {
      const protocol::SimSample s = run_.playback(now);
      if (s.frame.glasses) shown_frame_.glasses = s.frame.glasses;  // a dropout keeps the pose
      if (s.frame.joystick) shown_frame_.joystick = s.frame.joystick;
      shown_frame_.buttons = s.frame.buttons;
    } else {
      const DriveKeys keys = read_keys(gl_.window());
      const std::uint64_t target = drive_clock_.target(now, step_);
      while (step_ < target) {
        state_ = drive_step(state_, keys, 1.0 / kStepHz);
        ++step_;
        if (recording() && !recorder_.add(step_, state_) && !warned_full_) {
          warned_full_ = true;
          spdlog::warn(
              "imc-tracksim: the recording is full at {} s (script limits); later motion is not "
              "recorded",
              recorder_.recorded_s());
        }
      }
      shown_frame_ = drive_frame(state_);
      std::lock_guard lock(mutex_);
      published_.frame = shown_frame_;
    }
    if (shown_frame_.glasses) shown_.glasses = to_render(*shown_frame_.glasses);
    if (shown_frame_.joystick) shown_.joystick = to_render(*shown_frame_.joystick);
    shown_.trigger = static_cast<float>(shown_frame_.buttons ? shown_frame_.buttons->trigger : 0.0);
  }

  // The overview on the left half, the glasses' view on the right.
  void draw() {
    int w = 0, h = 0;
    glfwGetFramebufferSize(gl_.window(), &w, &h);
    const int half = w / 2;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glEnable(GL_SCISSOR_TEST);
    const float aspect_left = h > 0 ? float(half) / float(h) : 1.0f;
    const float aspect_right = h > 0 ? float(w - half) / float(h) : 1.0f;
    glViewport(0, 0, half, h);
    glScissor(0, 0, half, h);
    renderer_.draw(view_.overview(shown_, aspect_left));
    glViewport(half, 0, w - half, h);
    glScissor(half, 0, w - half, h);
    renderer_.draw(view_.glasses_view(shown_, aspect_right));
    glDisable(GL_SCISSOR_TEST);
  }

  bool screenshot() {
    const auto written = render::write_png(read_window(gl_.window()), run_.screenshot_path);
    if (!written) {
      std::fprintf(stderr, "imc-tracksim: --window: %s\n", written.error().message().c_str());
      return false;
    }
    spdlog::info("imc-tracksim: screenshot {}", run_.screenshot_path);
    return true;
  }

  const WindowRun& run_;
  render::GlContext& gl_;
  render::ViewRenderer& renderer_;
  const render::TrackSimView& view_;
  ScriptRecorder recorder_;
  DriveClock drive_clock_{kStepHz, kMaxCatchUpSteps};
  DriveState state_;
  std::uint64_t step_ = 0;
  bool warned_full_ = false;
  render::TrackSimState shown_;
  protocol::TrackingFrame shown_frame_;
  // What the server answers while driving: the latest published frame.
  std::mutex mutex_;
  protocol::SimSample published_;
  std::atomic<bool> stop_{false};
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_ =
      boost::asio::make_work_guard(io_);
  protocol::net::SteadyClock clock_;
  protocol::net::TrackingServer server_;  // after what its frame source reads
  boost::asio::signal_set signals_;
  std::thread io_thread_;
};

}  // namespace

int run_window(const WindowRun& run, const config::Config& config) {
  render::WindowOptions wo;
  wo.width = run.width;
  wo.height = run.height;
  wo.visible = true;
  wo.title = "imc-tracksim";
  auto gl = render::GlContext::create(wo);
  if (!gl) return fail(2, gl.error().message());
  auto renderer = render::ViewRenderer::create();
  if (!renderer) return fail(1, renderer.error().message());
  const render::TrackSimView view(drawn_screens(config));

  std::ofstream record_file;
  const bool recording = !run.record_script_path.empty();
  if (recording) {
    record_file.open(run.record_script_path, std::ios::binary | std::ios::trunc);
    if (!record_file) return fail(1, run.record_script_path + ": cannot open for writing");
  }
  WindowSession session(run, *gl.value(), *renderer.value(), view);
  if (auto started = session.start_server(); !started) return fail(1, started.error().message());
  const int rc = session.loop();
  session.stop_server();
  if (recording) {
    const std::string text = session.recorder().finish();
    record_file.write(text.data(), static_cast<std::streamsize>(text.size()));
    record_file.close();
    if (!record_file) return fail(1, run.record_script_path + ": write failed");
    spdlog::info("imc-tracksim: recorded {} s of motion to {}", session.recorder().recorded_s(),
                 run.record_script_path);
  }
  return rc;
}

}  // namespace imc::tracksim::gui
