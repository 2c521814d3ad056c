// InputFrame: one sample of everything the master's tools read (glasses pose, joystick
// pose and buttons) with the timestamp the frame itself carries, never the wall clock,
// so the same input stream always yields the same command log. InputAssembler builds
// frames from tracking replies (joystick emulation markers) or a real joystick and
// holds the last good pose through gaps. Plain values, single-threaded; not replicated,
// but deterministic (no libm transcendentals).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "protocol/tracking.h"

namespace imc::master {

using DVec3 = std::array<double, 3>;
using DQuat = std::array<double, 4>;  // w, x, y, z

struct Pose {
  DVec3 position{0.0, 0.0, 0.0};  // metres, room frame (DESIGN.md §6)
  DQuat rotation{1.0, 0.0, 0.0, 0.0};
  bool operator==(const Pose&) const = default;
};

// Joystick buttons, DESIGN.md §6 numbering: 1 trigger (analog), 2 pull out,
// 3 increase cursor size, 4 push in, 5 decrease cursor size.
struct Buttons {
  double trigger = 0.0;  // 0..1
  bool pull_out = false;
  bool cursor_up = false;
  bool push_in = false;
  bool cursor_down = false;
  [[nodiscard]] bool trigger_pressed() const { return trigger >= 0.5; }
  bool operator==(const Buttons&) const = default;
};

struct InputFrame {
  std::uint64_t timestamp_us = 0;  // from the frame's source (capture, tracking reply order)
  Pose glasses;
  Pose joystick;
  Buttons buttons;
  bool glasses_tracked = false;  // false: pose held from an earlier frame (or default)
  bool joystick_tracked = false;
  bool operator==(const InputFrame&) const = default;
};

// A real joystick's state as the program reads it (GLFW lives in the program).
struct JoystickSample {
  Buttons buttons;
};

class InputAssembler {
 public:
  // A reply without a target keeps that target's last pose (and marks it untracked);
  // absent joystick markers read as all released unless a real joystick is attached.
  InputFrame from_tracking(const protocol::TrackingFrame& reply, std::uint64_t timestamp_us);
  // Buttons from a real joystick replace the emulation markers from then on.
  void set_joystick(const JoystickSample& sample);
  void detach_joystick() { joystick_.reset(); }

 private:
  Pose glasses_{{0.0, 1.7, 0.3}, {1.0, 0.0, 0.0, 0.0}};
  Pose joystick_pose_{{0.2, 1.3, 0.0}, {1.0, 0.0, 0.0, 0.0}};
  std::optional<JoystickSample> joystick_;
};

}  // namespace imc::master
