// imc-tracksim --window's keyboard driving (tracksim/drive.h): held keys
// and a time step move the glasses and the joystick together; the recorder's script
// replays the driven frames exactly at its waypoints and the buttons at every step.
#include "tracksim/drive.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

using namespace imc::protocol;
using namespace imc::tracksim;

namespace {

constexpr int kStepHz = 100;
constexpr double kDt = 1.0 / kStepHz;

DriveState hold(DriveState s, const DriveKeys& k, int steps) {
  for (int i = 0; i < steps; ++i) s = drive_step(s, k, kDt);
  return s;
}

// The joystick's offset from the glasses, turned back into the head's yaw frame.
std::array<double, 3> offset_in_head_frame(const DriveState& s) {
  const TrackedPose j = drive_joystick(s);
  const double dx = j.position[0] - s.head[0], dy = j.position[1] - s.head[1],
               dz = j.position[2] - s.head[2];
  double sn = 0.0, cs = 1.0;
  drive_detail::yaw_sin_cos(s.yaw_deg, sn, cs);
  return {dx * cs - dz * sn, dy, dx * sn + dz * cs};
}

}  // namespace

TEST_CASE("tracksim drive: no key held changes nothing") {
  const DriveState start;
  CHECK(hold(start, DriveKeys{}, 500) == start);
  DriveKeys w;
  w.forward = true;
  CHECK(drive_step(start, w, 0.0) == start);
  CHECK(drive_step(start, w, -1.0) == start);
  CHECK(drive_step(start, w, std::nan("")) == start);
}

TEST_CASE("tracksim drive: the start pose is the default script's, joystick included") {
  const TrackingFrame f = drive_frame(DriveState{});
  REQUIRE(f.glasses);
  REQUIRE(f.joystick);
  REQUIRE(f.buttons);
  CHECK(f.glasses->position == std::array<double, 3>{0.0, 1.7, 0.6});
  CHECK(f.glasses->rotation == ypr_degrees_to_quaternion(0.0, -12.0, 0.0));
  CHECK(f.joystick->position == std::array<double, 3>{0.2, 1.3, 0.25});
  CHECK(f.joystick->rotation == f.glasses->rotation);
  CHECK(*f.buttons == JoystickButtons{});
}

TEST_CASE("tracksim drive: W walks along the view, A/D sideways, E/Q up and down") {
  DriveKeys k;
  k.forward = true;
  DriveState s = hold(DriveState{}, k, 100);  // 1 s at 1 m/s towards the front wall (-z)
  CHECK(s.head == std::array<double, 3>{0.0, 1.7, -0.4});
  k = {};
  k.right = true;
  s = hold(s, k, 50);
  CHECK(s.head == std::array<double, 3>{0.5, 1.7, -0.4});
  k = {};
  k.down = true;
  s = hold(s, k, 20);
  CHECK(s.head == std::array<double, 3>{0.5, 1.5, -0.4});
  k = {};
  k.back = true;
  k.left = true;
  k.up = true;
  s = hold(s, k, 10);
  CHECK(s.head == std::array<double, 3>{0.4, 1.6, -0.3});
  CHECK(s.yaw_deg == 0.0);
  CHECK(s.pitch_deg == -12.0);
}

TEST_CASE("tracksim drive: arrows turn and tilt the head; W then walks the new way") {
  DriveKeys k;
  k.turn_left = true;
  DriveState s = hold(DriveState{}, k, 150);  // 1.5 s at 60 deg/s
  CHECK(s.yaw_deg == 90.0);
  k = {};
  k.forward = true;
  s = hold(s, k, 100);  // facing -x now
  CHECK(s.head[0] == doctest::Approx(-1.0).epsilon(1e-12));
  CHECK(s.head[2] == doctest::Approx(0.6).epsilon(1e-12));
  k = {};
  k.turn_right = true;
  s = hold(s, k, 600);  // 360 degrees: wraps, stays in [-180, 180)
  CHECK(s.yaw_deg == 90.0);
  k = {};
  k.look_up = true;
  s = hold(s, k, 50);
  CHECK(s.pitch_deg == doctest::Approx(18.0));
  s = hold(s, k, 500);
  CHECK(s.pitch_deg == kDrivePitchLimitDeg);
  CHECK(drive_glasses(s).rotation == ypr_degrees_to_quaternion(90.0, 85.0, 0.0));
}

TEST_CASE(
    "tracksim drive: the joystick moves with the glasses and keeps its offset in the head's "
    "frame") {
  DriveKeys k;
  k.turn_left = true;
  k.forward = true;
  DriveState s = hold(DriveState{}, k, 150);
  CHECK(s.yaw_deg == 90.0);
  // Facing -x, the wand 0.2 m to the right is towards -z, 0.35 m ahead towards -x.
  const TrackedPose j = drive_joystick(s);
  CHECK(j.position[0] == doctest::Approx(s.head[0] - 0.35).epsilon(1e-9));
  CHECK(j.position[1] == doctest::Approx(s.head[1] - 0.4).epsilon(1e-9));
  CHECK(j.position[2] == doctest::Approx(s.head[2] - 0.2).epsilon(1e-9));
  CHECK(j.rotation == drive_glasses(s).rotation);
  for (int axis = 0; axis < 3; ++axis)
    CHECK(offset_in_head_frame(s)[axis] ==
          doctest::Approx(DriveState{}.wand_offset[axis]).epsilon(1e-3));
  // I/K/J/L/U/O move only the wand, relative to the head.
  k = {};
  k.wand_forward = true;
  k.wand_up = true;
  const DriveState w = hold(s, k, 20);
  CHECK(w.head == s.head);
  CHECK(w.wand_offset == std::array<double, 3>{0.2, -0.3, -0.45});
  k = {};
  k.wand_left = true;
  CHECK(hold(w, k, 1000).wand_offset[0] == -kDriveWandReachM);
}

TEST_CASE("tracksim drive: shift is faster, ctrl slower, both multiply") {
  DriveKeys k;
  k.forward = true;
  k.fast = true;
  CHECK(hold(DriveState{}, k, 10).head[2] == doctest::Approx(0.6 - 0.3));
  k.fast = false;
  k.slow = true;
  CHECK(hold(DriveState{}, k, 40).head[2] == doctest::Approx(0.6 - 0.1));
  k.fast = true;
  CHECK(hold(DriveState{}, k, 40).head[2] == doctest::Approx(0.6 - 0.3));
  k = {};
  k.turn_left = true;
  k.fast = true;
  CHECK(hold(DriveState{}, k, 50).yaw_deg == doctest::Approx(90.0));
}

TEST_CASE("tracksim drive: the head stays in the room, above the floor") {
  DriveKeys k;
  k.down = true;
  k.fast = true;
  DriveState s = hold(DriveState{}, k, 1000);
  CHECK(s.head[1] == kDriveHeadMinY);
  k = {};
  k.up = true;
  k.back = true;
  k.fast = true;
  s = hold(s, k, 1000);
  CHECK(s.head[1] == kDriveHeadMaxY);
  CHECK(s.head[2] == kDriveRoomHalfM);
}

TEST_CASE("tracksim drive: the trigger ramps 0 to 1 in 0.25 s; buttons follow their keys; reset") {
  DriveKeys k;
  k.trigger = true;
  k.pull_out = true;
  DriveState s = hold(DriveState{}, k, 10);
  CHECK(s.trigger == doctest::Approx(0.4));
  CHECK(s.pull_out);
  s = hold(s, k, 15);
  CHECK(s.trigger == 1.0);
  s = hold(s, k, 100);
  CHECK(s.trigger == 1.0);
  k = {};
  k.push_in = true;
  k.cursor_up = true;
  k.cursor_down = true;
  s = hold(s, k, 5);
  CHECK(s.trigger == doctest::Approx(0.8));
  CHECK_FALSE(s.pull_out);
  CHECK(s.push_in);
  CHECK(s.cursor_up);
  CHECK(s.cursor_down);
  // The emulated markers of DESIGN.md §6: joy0 [trigger,pull_out,cursor_up], joy1
  // [push_in,cursor_down,0].
  const auto line = write_reply(drive_frame(s));
  REQUIRE(line.ok());
  CHECK(line->find("MarkerPos joy0 [0.8,0,1] MarkerPos joy1 [1,1,0]") != std::string::npos);
  const auto back = parse_reply(line.value());
  REQUIRE(back.ok());
  CHECK(back->buttons->trigger == s.trigger);
  CHECK(back->buttons->push_in);
  k = {};
  k.reset = true;
  k.forward = true;
  CHECK(drive_step(s, k, kDt) == DriveState{});
}

namespace {

// A drive of 6 s with every kind of key, and the state after each step.
std::vector<DriveState> drive_session() {
  std::vector<DriveState> states{DriveState{}};
  auto run = [&](DriveKeys k, int steps) {
    for (int i = 0; i < steps; ++i) states.push_back(drive_step(states.back(), k, kDt));
  };
  DriveKeys k;
  run(k, 30);
  k.forward = true;
  k.turn_left = true;
  run(k, 73);
  k.trigger = true;
  k.fast = true;
  run(k, 41);
  k = {};
  k.pull_out = true;
  k.look_down = true;
  k.wand_left = true;
  run(k, 57);
  k.pull_out = false;
  k.cursor_up = true;
  run(k, 3);
  k = {};
  k.slow = true;
  k.right = true;
  k.turn_right = true;
  k.trigger = true;
  run(k, 12);
  k.trigger = false;
  k.push_in = true;
  k.cursor_down = true;
  run(k, 90);
  k = {};
  run(k, 200);
  k.turn_right = true;
  k.fast = true;
  run(k, 93);  // ends between waypoints (599 steps)
  return states;
}

}  // namespace

TEST_CASE("tracksim drive: the recorded script replays the driven frames") {
  const std::vector<DriveState> states = drive_session();
  constexpr int kWaypointSteps = 5;
  ScriptRecorder rec(kStepHz, kWaypointSteps);
  for (std::size_t i = 0; i < states.size(); ++i) REQUIRE(rec.add(i, states[i]));
  const std::size_t last = states.size() - 1;
  CHECK(rec.recorded_s() == static_cast<double>(last) / kStepHz);
  const std::string text = rec.finish();
  auto parsed = TrackSimScript::parse(text, "recorded.track");
  REQUIRE_MESSAGE(parsed.ok(), parsed.error());
  const TrackSimScript& script = parsed.value();
  CHECK(script.duration_s() == static_cast<double>(last) / kStepHz);
  CHECK(script.glasses().size() == last / kWaypointSteps + 2);  // every 5th step and the last
  for (std::size_t i = 0; i < states.size(); ++i) {
    CAPTURE(i);
    const double t = static_cast<double>(i) / kStepHz;
    const SimSample got = script.sample(t);
    const TrackingFrame want = drive_frame(states[i]);
    REQUIRE(got.frame.buttons);
    CHECK(got.frame.buttons->pull_out == want.buttons->pull_out);
    CHECK(got.frame.buttons->cursor_up == want.buttons->cursor_up);
    CHECK(got.frame.buttons->push_in == want.buttons->push_in);
    CHECK(got.frame.buttons->cursor_down == want.buttons->cursor_down);
    if (i % kWaypointSteps != 0 && i != last) continue;
    CHECK(got.frame == want);  // poses and trigger, bit for bit
  }
  // Between waypoints the script interpolates: close to the drive, not equal.
  const TrackingFrame mid = script.sample(0.52).frame;
  CHECK(mid.glasses->position[2] ==
        doctest::Approx(drive_frame(states[52]).glasses->position[2]).epsilon(1e-3));
}

TEST_CASE("tracksim drive: the recorder's script text") {
  ScriptRecorder rec(kStepHz, 10);
  DriveState s;
  REQUIRE(rec.add(0, s));
  DriveKeys k;
  k.forward = true;
  for (std::uint64_t i = 1; i <= 9; ++i) REQUIRE(rec.add(i, s = drive_step(s, k, kDt)));
  k.trigger = true;
  k.cursor_up = true;
  REQUIRE(rec.add(10, s = drive_step(s, k, kDt)));
  k = {};
  REQUIRE(rec.add(11, s = drive_step(s, k, kDt)));
  CHECK(rec.finish() ==
        "imc-tracksim-script 1\n"
        "# Recorded by imc-tracksim --window: a waypoint every 0.1 s, buttons at 0.01 s steps.\n"
        "glasses 0 pos 0 1.7 0.6 ypr 0 -12 0\n"
        "joystick 0 pos 0.2 1.3 0.25 ypr 0 -12 0\n"
        "press 0.1 cursor_up\n"
        "glasses 0.1 pos 0 1.7 0.5 ypr 0 -12 0\n"
        "joystick 0.1 pos 0.2 1.3 0.15 ypr 0 -12 0\n"
        "trigger 0 0\n"
        "trigger 0.1 0.04\n"
        "release 0.11 cursor_up\n"
        "glasses 0.11 pos 0 1.7 0.5 ypr 0 -12 0\n"
        "joystick 0.11 pos 0.2 1.3 0.15 ypr 0 -12 0\n"
        "trigger 0.11 0\n");
}

TEST_CASE("tracksim drive: a full recorder keeps what fits and still parses") {
  ScriptLimits small;
  small.max_entries = 40;
  ScriptRecorder rec(kStepHz, 5, small);
  DriveState s;
  DriveKeys k;
  k.forward = true;
  std::uint64_t kept = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    if (!rec.add(i, s)) break;
    kept = i;
    s = drive_step(s, k, kDt);
  }
  CHECK(rec.full());
  CHECK_FALSE(rec.add(kept + 1, s));
  CHECK(rec.recorded_s() == static_cast<double>(kept) / kStepHz);
  auto parsed = TrackSimScript::parse(rec.finish(), "full.track", small);
  REQUIRE_MESSAGE(parsed.ok(), parsed.error());
  CHECK(parsed->duration_s() == static_cast<double>(kept) / kStepHz);
}

TEST_CASE("tracksim drive: the clock's steps follow time, a stall pauses them") {
  DriveClock clock(100, 10);
  CHECK(clock.target(0.0, 0) == 0);
  CHECK(clock.target(0.0549, 0) == 5);  // floor(5.49)
  CHECK(clock.target(0.1, 5) == 10);
  CHECK(clock.paused_steps() == 0);
  // A 2 s stall: only 10 steps are caught up, the other 190 are paused for good.
  CHECK(clock.target(2.1, 10) == 20);
  CHECK(clock.paused_steps() == 190);
  CHECK(clock.target(2.15, 20) == 25);  // later steps come 1.9 s later
  CHECK(clock.target(2.15, 25) == 25);  // nothing due twice
  // Exactly the catch-up limit is no stall.
  CHECK(clock.target(2.25, 25) == 35);
  CHECK(clock.paused_steps() == 190);
}
