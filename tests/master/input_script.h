// Test helper: builds InputFrame streams at 50 Hz from waypoints (joystick moves,
// button holds), with timestamps from the script itself, like a tracksim session.
#pragma once

#include <cstdint>
#include <vector>

#include "master/input_frame.h"
#include "master/tool_selection.h"

namespace imc::master::testing {

class InputScript {
 public:
  static constexpr std::uint64_t kFrameUs = 20000;  // 50 Hz

  InputScript(DVec3 glasses, DVec3 joystick) {
    frame_.glasses.position = glasses;
    frame_.joystick.position = joystick;
    frame_.glasses_tracked = frame_.joystick_tracked = true;
  }
  // Holds still for `seconds` with the current buttons.
  InputScript& hold(double seconds) { return move(frame_.joystick.position, seconds); }
  // Moves the joystick linearly to `to` over `seconds` (current buttons held).
  InputScript& move(DVec3 to, double seconds) {
    const DVec3 from = frame_.joystick.position;
    const int n = static_cast<int>(seconds * 50.0 + 0.5);
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      for (int k = 0; k < 3; ++k) frame_.joystick.position[k] = from[k] + (to[k] - from[k]) * t;
      push();
    }
    return *this;
  }
  InputScript& glasses(DVec3 at) {
    frame_.glasses.position = at;
    return *this;
  }
  InputScript& trigger(bool on) {
    frame_.buttons.trigger = on ? 1.0 : 0.0;
    return push();
  }
  InputScript& pull_out(bool on) {
    frame_.buttons.pull_out = on;
    return push();
  }
  InputScript& push_in(bool on) {
    frame_.buttons.push_in = on;
    return push();
  }
  InputScript& cursor_up() {
    frame_.buttons.cursor_up = true;
    push();
    frame_.buttons.cursor_up = false;
    return push();
  }
  InputScript& cursor_down() {
    frame_.buttons.cursor_down = true;
    push();
    frame_.buttons.cursor_down = false;
    return push();
  }
  // Walks to a tool, clicks it, and walks back to `back`.
  InputScript& click_tool(room::ToolId id, DVec3 back) {
    move(room::tool(id).position, 0.4).hold(0.06).trigger(true).hold(0.06).trigger(false);
    return move(back, 0.4);
  }
  const std::vector<InputFrame>& frames() const { return frames_; }

 private:
  InputScript& push() {
    frame_.timestamp_us = t_us_;
    t_us_ += kFrameUs;
    frames_.push_back(frame_);
    return *this;
  }
  InputFrame frame_;
  std::uint64_t t_us_ = 1000000;
  std::vector<InputFrame> frames_;
};

// The scripted session of issue 5: select a blob, drag, sculpt, paint, switch to
// landscape, raise hills, drag one, draw a pipe and extend it, draw a second pipe.
inline std::vector<InputFrame> scripted_session() {
  const DVec3 blob_eyes{0.0, 1.5, 0.7}, blob_hand{0.0, 1.3, 0.3};
  InputScript s(blob_eyes, blob_hand);
  s.hold(0.2).click_tool(room::ToolId::blob_sphere, blob_hand);
  s.trigger(true).move({0.02, 1.4, 0.35}, 0.4).trigger(false).hold(0.1);  // drag
  s.move(blob_hand, 0.2).pull_out(true).hold(0.3).pull_out(false);        // sculpt out
  s.move({0.05, 1.28, 0.3}, 0.1).push_in(true).hold(0.2).push_in(false);  // sculpt in
  s.click_tool(room::ToolId::paint_mode, blob_hand)
      .trigger(true)
      .move({-0.05, 1.3, 0.3}, 0.3)
      .trigger(false);
  const DVec3 land_eyes{0.2, 1.7, 0.8}, land_hand{0.2, 1.0, 0.2};
  s.click_tool(room::ToolId::landscape, land_hand).glasses(land_eyes).hold(0.1);
  s.pull_out(true).move({-0.2, 1.0, 0.0}, 0.4).pull_out(false);  // raise hills
  s.trigger(true).move({0.2, 1.15, 0.2}, 0.4).trigger(false);    // drag a hill
  s.click_tool(room::ToolId::pipes, {0.0, 1.2, 0.0}).cursor_down().cursor_down().cursor_down();
  s.trigger(true).move({0.3, 1.3, -0.2}, 0.6).trigger(false).hold(0.1);  // pipe 1
  s.move({0.31, 1.3, -0.21}, 0.1)
      .trigger(true)
      .move({0.5, 1.5, -0.3}, 0.4)
      .trigger(false);  // extend it
  s.move({-0.4, 1.2, 0.0}, 0.3).trigger(true).move({-0.4, 1.5, 0.0}, 0.4).trigger(false);  // pipe 2
  return s.frames();
}

}  // namespace imc::master::testing
