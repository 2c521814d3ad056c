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

}  // namespace

int run_window(const WindowRun& run, const config::Config& config) {
  render::WindowOptions wo;
  wo.width = run.width;
  wo.height = run.height;
  wo.visible = true;
  wo.title = "imc-tracksim";
  auto created = render::GlContext::create(wo);
  if (!created) return fail(2, created.error().message());
  render::GlContext& gl = *created.value();
  auto renderer = render::ViewRenderer::create();
  if (!renderer) return fail(1, renderer.error().message());
  std::vector<render::ScreenGeometry> screens;
  for (const config::Screen& s : config.screens) {
    auto g = render::screen_from_config(s);
    if (g)
      screens.push_back(g.value());
    else
      spdlog::warn("imc-tracksim: {}; not drawn", g.error().message());
  }
  const render::TrackSimView view(screens);

  std::ofstream record_file;
  const bool recording = !run.record_script_path.empty();
  if (recording) {
    record_file.open(run.record_script_path, std::ios::binary | std::ios::trunc);
    if (!record_file) return fail(1, run.record_script_path + ": cannot open for writing");
  }
  const int waypoint_steps = static_cast<int>(std::lround(run.record_interval_s * kStepHz));
  ScriptRecorder recorder(kStepHz, waypoint_steps);

  // What the server answers while driving: the latest published frame.
  std::mutex mutex;
  protocol::SimSample published;
  DriveState state;
  published.frame = drive_frame(state);
  protocol::net::FrameSource source =
      run.playback ? run.playback : protocol::net::FrameSource([&](double) {
        std::lock_guard lock(mutex);
        return published;
      });

  boost::asio::io_context io;
  auto work = boost::asio::make_work_guard(io);
  protocol::net::SteadyClock clock;
  protocol::net::TrackingServer server(io, clock, source);
  const std::string bind = run.bind;
  if (const auto started = server.start(bind, run.port); !started)
    return fail(1, started.error().message());
  std::printf("imc-tracksim: listening on %s:%u\n", bind.c_str(),
              static_cast<unsigned>(server.port()));
  std::fflush(stdout);
  std::atomic<bool> stop{false};
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (!ec) stop = true;
  });
  std::thread io_thread([&io] { io.run(); });
  if (run.playback)
    spdlog::info("imc-tracksim: --window plays {} (keys: Esc quits, F12 screenshot)",
                 run.playback_name);
  else
    spdlog::info(
        "imc-tracksim: --window keys: WASD walk, E/Q up/down, arrows turn and look, IJKL/O/U move "
        "the "
        "joystick, Shift faster, Ctrl slower, Space/1 trigger, 2 pull out, 3 cursor up, 4 push in, "
        "5 cursor down, Backspace reset, F12 screenshot, Esc quit");

  render::TrackSimState shown;
  protocol::TrackingFrame shown_frame = published.frame;
  auto draw = [&] {
    int w = 0, h = 0;
    glfwGetFramebufferSize(gl.window(), &w, &h);
    const int half = w / 2;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glEnable(GL_SCISSOR_TEST);
    const float aspect_left = h > 0 ? float(half) / float(h) : 1.0f;
    const float aspect_right = h > 0 ? float(w - half) / float(h) : 1.0f;
    glViewport(0, 0, half, h);
    glScissor(0, 0, half, h);
    renderer.value()->draw(view.overview(shown, aspect_left));
    glViewport(half, 0, w - half, h);
    glScissor(half, 0, w - half, h);
    renderer.value()->draw(view.glasses_view(shown, aspect_right));
    glDisable(GL_SCISSOR_TEST);
  };
  auto screenshot = [&]() -> bool {
    const auto written = render::write_png(read_window(gl.window()), run.screenshot_path);
    if (!written) {
      std::fprintf(stderr, "imc-tracksim: --window: %s\n", written.error().message().c_str());
      return false;
    }
    spdlog::info("imc-tracksim: screenshot {}", run.screenshot_path);
    return true;
  };

  int rc = 0;
  bool warned_full = false, f12_was_down = false;
  std::uint64_t step = 0, paused_steps = 0;
  if (recording) recorder.add(0, state);
  const auto t0 = std::chrono::steady_clock::now();
  auto next_frame = t0;
  double next_title_s = 0.0;
  while (true) {
    gl.poll_events();
    if (gl.should_close() || stop || glfwGetKey(gl.window(), GLFW_KEY_ESCAPE) == GLFW_PRESS) break;
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (run.exit_after_s > 0.0 && now >= run.exit_after_s) break;
    if (run.playback) {
      const protocol::SimSample s = run.playback(now);
      if (s.frame.glasses) shown_frame.glasses = s.frame.glasses;  // a dropout keeps the last pose
      if (s.frame.joystick) shown_frame.joystick = s.frame.joystick;
      shown_frame.buttons = s.frame.buttons;
    } else {
      const DriveKeys keys = read_keys(gl.window());
      std::uint64_t target = static_cast<std::uint64_t>(std::floor(now * kStepHz)) - paused_steps;
      if (target > step + kMaxCatchUpSteps) {
        paused_steps += target - step - kMaxCatchUpSteps;
        target = step + kMaxCatchUpSteps;
      }
      while (step < target) {
        state = drive_step(state, keys, 1.0 / kStepHz);
        ++step;
        if (recording && !recorder.add(step, state) && !warned_full) {
          warned_full = true;
          spdlog::warn(
              "imc-tracksim: the recording is full at {} s (script limits); later motion is not "
              "recorded",
              recorder.recorded_s());
        }
      }
      shown_frame = drive_frame(state);
      std::lock_guard lock(mutex);
      published.frame = shown_frame;
    }
    if (shown_frame.glasses) shown.glasses = to_render(*shown_frame.glasses);
    if (shown_frame.joystick) shown.joystick = to_render(*shown_frame.joystick);
    shown.trigger = static_cast<float>(shown_frame.buttons ? shown_frame.buttons->trigger : 0.0);
    if (now >= next_title_s) {
      glfwSetWindowTitle(gl.window(), title_of(shown_frame, recorder.recorded_s(), recording,
                                               recorder.full(), server.port())
                                          .c_str());
      next_title_s = now + 0.25;
    }
    draw();
    const bool f12 = glfwGetKey(gl.window(), GLFW_KEY_F12) == GLFW_PRESS;
    if (f12 && !f12_was_down && !run.screenshot_path.empty()) screenshot();
    f12_was_down = f12;
    gl.swap_buffers();
    next_frame += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(kFrameS));
    const auto after = std::chrono::steady_clock::now();
    if (next_frame > after)
      std::this_thread::sleep_until(next_frame);
    else
      next_frame = after;  // late: do not try to catch up frames
  }
  if (!run.screenshot_path.empty()) {
    draw();
    if (!screenshot()) rc = 1;
  }

  boost::asio::post(io, [&] {
    spdlog::info("imc-tracksim: window closed: {} requests, {} replies, {} skipped, {} bad",
                 server.stats().requests, server.stats().replies, server.stats().skipped,
                 server.stats().bad_requests);
    signals.cancel();
    server.close();
    work.reset();
    io.stop();
  });
  io_thread.join();

  if (recording) {
    const std::string text = recorder.finish();
    record_file.write(text.data(), static_cast<std::streamsize>(text.size()));
    record_file.close();
    if (!record_file) return fail(1, run.record_script_path + ": write failed");
    spdlog::info("imc-tracksim: recorded {} s of motion to {}", recorder.recorded_s(),
                 run.record_script_path);
  }
  return rc;
}

}  // namespace imc::tracksim::gui
