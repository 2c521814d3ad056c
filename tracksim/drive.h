// imc-tracksim --window's keyboard driving, as pure functions: held keys + a time step
// -> the next pose of the glasses and the joystick (they move together; the wand keeps
// its offset in the head's yaw frame), the tracking frame served for a pose, and the
// recorder that writes the driven motion as a script (docs/tracksim_script.md).
// Header-only so the protocol tests can use it without the program. No clock, no
// state beyond the values passed in; only + - * / round and the deterministic
// ypr_degrees_to_quaternion, so a recorded script replays the very same bits.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

#include "protocol/tracking.h"
#include "tracksim/script.h"

namespace imc::tracksim {

// The keys held during one step (the window maps GLFW keys onto these).
struct DriveKeys {
  bool forward = false, back = false, left = false, right = false, up = false,
       down = false;                                                                    // the body
  bool turn_left = false, turn_right = false, look_up = false, look_down = false;       // the head
  bool wand_forward = false, wand_back = false, wand_left = false, wand_right = false,  // the wand,
      wand_up = false, wand_down = false;  // relative to the head
  bool fast = false, slow = false;
  bool trigger = false, pull_out = false, push_in = false, cursor_up = false, cursor_down = false;
  bool reset = false;  // back to the start pose, everything released
};

struct DriveSpeeds {
  double walk_m_per_s = 1.0;
  double turn_deg_per_s = 60.0;
  double wand_m_per_s = 0.5;
  double trigger_per_s = 4.0;  // 0 -> 1 in 0.25 s; not changed by fast/slow
  double fast_factor = 3.0;
  double slow_factor = 0.25;
};

// Room frame (DESIGN.md §6). Values live on grids (positions and the trigger 0.1 mm /
// 1e-4, angles 0.001 degree) so that a recorded script prints them short and exactly.
struct DriveState {
  std::array<double, 3> head{0.0, 1.7, 0.6};
  double yaw_deg = 0.0;      // about +y, positive turns left; kept in [-180, 180)
  double pitch_deg = -12.0;  // about the head's x, positive looks up; [-85, 85]
  std::array<double, 3> wand_offset{0.2, -0.4, -0.35};  // joystick - head, in the head's yaw frame
  double trigger = 0.0;
  bool pull_out = false, cursor_up = false, push_in = false, cursor_down = false;
  bool operator==(const DriveState&) const = default;
};

inline constexpr double kDriveHeadMinY = 0.3, kDriveHeadMaxY = 2.5, kDriveRoomHalfM = 3.0;
inline constexpr double kDrivePitchLimitDeg = 85.0, kDriveWandReachM = 1.0;

namespace drive_detail {
inline double on_grid(double v, double per_unit) {
  return std::round(v * per_unit) / per_unit + 0.0;
}
inline double clamp(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}
inline double axis(bool plus, bool minus) {
  return (plus ? 1.0 : 0.0) - (minus ? 1.0 : 0.0);
}
// sin and cos of the yaw, from the deterministic half-angle quaternion.
inline void yaw_sin_cos(double yaw_deg, double& s, double& c) {
  const auto q = ypr_degrees_to_quaternion(yaw_deg, 0.0, 0.0);  // (cos y/2, 0, sin y/2, 0)
  s = 2.0 * q[0] * q[2];
  c = q[0] * q[0] - q[2] * q[2];
}
}  // namespace drive_detail

// One step of `dt_s` seconds (a negative or NaN dt moves nothing; buttons still follow
// the keys). Forward is the head's yaw direction, level; up is +y.
inline DriveState drive_step(const DriveState& s, const DriveKeys& k, double dt_s,
                             const DriveSpeeds& v = {}) {
  using namespace drive_detail;
  if (k.reset) return DriveState{};
  const double dt = dt_s > 0.0 ? dt_s : 0.0;
  const double f = (k.fast ? v.fast_factor : 1.0) * (k.slow ? v.slow_factor : 1.0);
  DriveState n = s;
  double sn = 0.0, cs = 1.0;
  yaw_sin_cos(s.yaw_deg, sn, cs);
  const double fwd = axis(k.forward, k.back) * v.walk_m_per_s * f * dt;
  const double side = axis(k.right, k.left) * v.walk_m_per_s * f * dt;
  const double rise = axis(k.up, k.down) * v.walk_m_per_s * f * dt;
  // forward = (-sin, 0, -cos), right = (cos, 0, -sin)
  n.head[0] =
      on_grid(clamp(s.head[0] - fwd * sn + side * cs, -kDriveRoomHalfM, kDriveRoomHalfM), 1e4);
  n.head[1] = on_grid(clamp(s.head[1] + rise, kDriveHeadMinY, kDriveHeadMaxY), 1e4);
  n.head[2] =
      on_grid(clamp(s.head[2] - fwd * cs - side * sn, -kDriveRoomHalfM, kDriveRoomHalfM), 1e4);
  double yaw =
      on_grid(s.yaw_deg + axis(k.turn_left, k.turn_right) * v.turn_deg_per_s * f * dt, 1e3);
  while (yaw >= 180.0) yaw -= 360.0;
  while (yaw < -180.0) yaw += 360.0;
  n.yaw_deg = yaw;
  n.pitch_deg =
      on_grid(clamp(s.pitch_deg + axis(k.look_up, k.look_down) * v.turn_deg_per_s * f * dt,
                    -kDrivePitchLimitDeg, kDrivePitchLimitDeg),
              1e3);
  const double wand = v.wand_m_per_s * f * dt;
  const double d[3] = {axis(k.wand_right, k.wand_left) * wand, axis(k.wand_up, k.wand_down) * wand,
                       axis(k.wand_back, k.wand_forward) * wand};
  for (int i = 0; i < 3; ++i)
    n.wand_offset[i] =
        on_grid(clamp(s.wand_offset[i] + d[i], -kDriveWandReachM, kDriveWandReachM), 1e4);
  n.trigger =
      on_grid(clamp(s.trigger + (k.trigger ? 1.0 : -1.0) * v.trigger_per_s * dt, 0.0, 1.0), 1e4);
  n.pull_out = k.pull_out;
  n.push_in = k.push_in;
  n.cursor_up = k.cursor_up;
  n.cursor_down = k.cursor_down;
  return n;
}

// The glasses: at the head, looking along yaw then pitch (ypr YAW PITCH 0).
inline protocol::TrackedPose drive_glasses(const DriveState& s) {
  return {s.head, ypr_degrees_to_quaternion(s.yaw_deg, s.pitch_deg, 0.0)};
}

// The joystick: the head plus the offset turned by the yaw, pointing where the head looks.
inline protocol::TrackedPose drive_joystick(const DriveState& s) {
  using namespace drive_detail;
  double sn = 0.0, cs = 1.0;
  yaw_sin_cos(s.yaw_deg, sn, cs);
  const auto& o = s.wand_offset;
  return {{on_grid(s.head[0] + o[0] * cs + o[2] * sn, 1e4), on_grid(s.head[1] + o[1], 1e4),
           on_grid(s.head[2] - o[0] * sn + o[2] * cs, 1e4)},
          ypr_degrees_to_quaternion(s.yaw_deg, s.pitch_deg, 0.0)};
}

// The frame served for a driven pose: both targets and the joy0/joy1 markers.
inline protocol::TrackingFrame drive_frame(const DriveState& s) {
  protocol::TrackingFrame f;
  f.glasses = drive_glasses(s);
  f.joystick = drive_joystick(s);
  protocol::JoystickButtons b;
  b.trigger = s.trigger;
  b.pull_out = s.pull_out;
  b.cursor_up = s.cursor_up;
  b.push_in = s.push_in;
  b.cursor_down = s.cursor_down;
  f.buttons = b;
  return f;
}

// The drive's fixed steps against the window's clock: which step the drive should have
// reached at `now_s` (seconds since the start). A stall longer than `max_catch_up`
// steps (the first frame compiling shaders, a window being dragged) pauses the drive
// and the recording's clock instead: the keys read after it are not applied to the
// time it took, and later steps come that much later.
class DriveClock {
 public:
  DriveClock(int step_hz, std::uint64_t max_catch_up)
      : step_hz_(step_hz > 0 ? step_hz : 1), max_catch_up_(max_catch_up) {}
  // `step`: the step the drive is at (it runs steps step+1 .. the result). Times come in
  // order.
  std::uint64_t target(double now_s, std::uint64_t step) {
    std::uint64_t t = static_cast<std::uint64_t>(std::floor(now_s * step_hz_)) - paused_steps_;
    if (t > step + max_catch_up_) {
      paused_steps_ += t - step - max_catch_up_;
      t = step + max_catch_up_;
    }
    return t;
  }
  std::uint64_t paused_steps() const { return paused_steps_; }

 private:
  int step_hz_;
  std::uint64_t max_catch_up_;
  std::uint64_t paused_steps_ = 0;
};

// Writes driven motion as a script: the state after every step (1/step_hz s each, steps
// 0, 1, 2, ...) goes in; a waypoint of both targets every `waypoint_steps` steps (and at
// the last step), button presses and releases at the step they happen, trigger keys
// where the value at a waypoint changed (plus the key holding the value before the
// change). Sampling the parsed script at a waypoint's time, or its buttons at any
// step's time, gives exactly the driven frame. Stays within the script limits: once the
// next step would break them the recorder is full and keeps what it has.
class ScriptRecorder {
 public:
  ScriptRecorder(int step_hz, int waypoint_steps, const ScriptLimits& limits = {})
      : step_hz_(step_hz > 0 ? step_hz : 1),
        waypoint_steps_(waypoint_steps > 0 ? waypoint_steps : 1),
        limits_(limits) {
    text_ = "imc-tracksim-script 1\n# Recorded by imc-tracksim --window: a waypoint every " +
            number(static_cast<double>(waypoint_steps_) / step_hz_) + " s, buttons at " +
            number(1.0 / step_hz_) + " s steps.\n";
  }

  // The state after `step` steps; steps come in order, one after another from 0.
  // False (and nothing kept) once the recorder is full.
  bool add(std::uint64_t step, const DriveState& s) {
    if (full_) return false;
    std::string chunk;
    std::size_t entries = 0;
    const bool pressed[4] = {s.pull_out, s.cursor_up, s.push_in, s.cursor_down};
    const double t = time_of(step);
    for (int b = 0; b < 4; ++b) {
      if (pressed[b] == buttons_[b]) continue;
      chunk += (pressed[b] ? "press " : "release ") + number(t) + " " + kButtons[b] + "\n";
      ++entries;
    }
    const bool waypoint = step % static_cast<std::uint64_t>(waypoint_steps_) == 0;
    TriggerPlan plan;
    if (waypoint) waypoint_lines(t, s, chunk, entries, plan);
    // Keep room for finish(): one more waypoint pair and two trigger keys.
    constexpr std::size_t kReserveBytes = 512, kReserveEntries = 4;
    if (entries_ + entries + kReserveEntries > limits_.max_entries ||
        text_.size() + chunk.size() + kReserveBytes > limits_.max_bytes) {
      full_ = true;
      return false;
    }
    text_ += chunk;
    entries_ += entries;
    for (int b = 0; b < 4; ++b) buttons_[b] = pressed[b];
    if (waypoint) commit(t, s, plan);
    last_step_ = step;
    last_ = s;
    has_last_ = true;
    return true;
  }

  // The script: ends with a waypoint at the last step added.
  std::string finish() const {
    std::string out = text_;
    if (has_last_ && last_step_ % static_cast<std::uint64_t>(waypoint_steps_) != 0) {
      std::size_t entries = 0;
      TriggerPlan plan;
      waypoint_lines(time_of(last_step_), last_, out, entries, plan);
    }
    return out;
  }

  bool full() const { return full_; }
  double recorded_s() const { return has_last_ ? time_of(last_step_) : 0.0; }

  // Shortest fixed notation that reads back as the same double; no "-0".
  static std::string number(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v + 0.0, std::chars_format::fixed);
    return std::string(buf, r.ptr);
  }

 private:
  static constexpr const char* kButtons[4] = {"pull_out", "cursor_up", "push_in", "cursor_down"};
  struct TriggerPlan {
    bool emitted = false;  // a key at this waypoint
  };

  double time_of(std::uint64_t step) const { return static_cast<double>(step) / step_hz_; }

  void waypoint_lines(double t, const DriveState& s, std::string& out, std::size_t& entries,
                      TriggerPlan& plan) const {
    const std::string ts = number(t);
    const std::string ypr = " ypr " + number(s.yaw_deg) + " " + number(s.pitch_deg) + " 0\n";
    const protocol::TrackedPose j = drive_joystick(s);
    out += "glasses " + ts + " pos " + number(s.head[0]) + " " + number(s.head[1]) + " " +
           number(s.head[2]) + ypr;
    out += "joystick " + ts + " pos " + number(j.position[0]) + " " + number(j.position[1]) + " " +
           number(j.position[2]) + ypr;
    entries += 2;
    // Before the first key the trigger reads that key's value, so an unchanged 0 needs none.
    if (s.trigger != key_value_) {
      if (has_waypoint_ && !waypoint_keyed_) {  // hold the old value up to the change
        out += "trigger " + number(waypoint_t_) + " " + number(key_value_) + "\n";
        ++entries;
      }
      out += "trigger " + ts + " " + number(s.trigger) + "\n";
      ++entries;
      plan.emitted = true;
    }
  }

  void commit(double t, const DriveState& s, const TriggerPlan& plan) {
    if (plan.emitted) key_value_ = s.trigger;
    waypoint_keyed_ = plan.emitted;
    waypoint_t_ = t;
    has_waypoint_ = true;
  }

  int step_hz_;
  int waypoint_steps_;
  ScriptLimits limits_;
  std::string text_;
  std::size_t entries_ = 0;
  bool full_ = false;
  bool buttons_[4] = {false, false, false, false};
  double key_value_ = 0.0;  // the trigger's value as the keys so far give it
  bool has_waypoint_ = false, waypoint_keyed_ = false;
  double waypoint_t_ = 0.0;
  std::uint64_t last_step_ = 0;
  DriveState last_;
  bool has_last_ = false;
};

}  // namespace imc::tracksim
