// imc-tracksim's script: parse errors (exact, line-numbered), evaluation at given
// times, deterministic noise and dropouts, and the bundled default script.
#include "tracksim/script.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

using namespace imc::protocol;
using namespace imc::tracksim;

namespace {

std::string error_of(const std::string& body) {
  auto r = TrackSimScript::parse("imc-tracksim-script 1\n" + body, "t.track");
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

TrackSimScript parse_ok(const std::string& body) {
  auto r = TrackSimScript::parse("imc-tracksim-script 1\n" + body, "t.track");
  REQUIRE_MESSAGE(r.ok(), r.error());
  return r.value();
}

std::string read_default_script() {
  std::ifstream in(std::string(IMC_SOURCE_DIR) + "/tracksim/scripts/default.track",
                   std::ios::binary);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

TEST_CASE("tracksim script: header errors") {
  CHECK(TrackSimScript::parse("", "a.track").error().message() ==
        "a.track: missing the header line 'imc-tracksim-script 1'");
  CHECK(TrackSimScript::parse("# only a comment\n\nglasses 0 pos 0 0 0\n", "a.track")
            .error()
            .message() == "a.track:3: expected the header 'imc-tracksim-script 1', got 'glasses'");
  CHECK(TrackSimScript::parse("imc-tracksim-script 2\n", "a.track").error().message() ==
        "a.track:1: unsupported script version '2' (this build reads 1)");
  CHECK(TrackSimScript::parse("imc-tracksim-script 1 extra\n", "a.track").error().message() ==
        "a.track:1: unexpected 'extra' after the header");
  ScriptLimits small;
  small.max_bytes = 10;
  CHECK(TrackSimScript::parse("imc-tracksim-script 1\n", "a.track", small).error().message() ==
        "a.track: script of 22 bytes exceeds the limit of 10 bytes");
}

TEST_CASE("tracksim script: waypoint errors") {
  CHECK(error_of("jump 1\n") ==
        "t.track:2: unknown directive 'jump' (expected glasses, joystick, press, release, "
        "trigger, noise, drop, hide, seed or loop)");
  CHECK(error_of("glasses\n") ==
        "t.track:2: expected a number for the glasses time, got the end of the line");
  CHECK(error_of("glasses x pos 0 0 0\n") ==
        "t.track:2: expected a number for the glasses time, got 'x'");
  CHECK(error_of("glasses -1 pos 0 0 0\n") ==
        "t.track:2: the glasses time -1 is outside 0..10000000 s");
  CHECK(error_of("glasses 1 at 0 0 0\n") ==
        "t.track:2: expected 'pos' after the glasses time, got 'at'");
  CHECK(error_of("joystick 1 pos 0 0,5 0\n") ==
        "t.track:2: expected a number for the joystick y position, got '0,5'");
  CHECK(error_of("joystick 1 pos 0 0\n") ==
        "t.track:2: expected a number for the joystick z position, got the end of the line");
  CHECK(error_of("glasses 1 pos 0 0 0\nglasses 0.5 pos 0 0 0\n") ==
        "t.track:3: glasses waypoint at 0.5 s comes before the previous one");
  CHECK(error_of("glasses 1 pos 0 0 0 quat 1 0 0 1\n") ==
        "t.track:2: the glasses quaternion is not unit (|q|^2 = 2.000000)");
  CHECK(error_of("glasses 1 pos 0 0 0 quat 1 0 0\n") ==
        "t.track:2: expected a number for the glasses quaternion z, got the end of the line");
  CHECK(error_of("glasses 1 pos 0 0 0 ypr 0 4000 0\n") ==
        "t.track:2: the glasses pitch 4000 is outside -3600..3600 degrees");
  CHECK(error_of("glasses 1 pos 0 0 0 ypr 0 0 0 quat 1 0 0 0\n") ==
        "t.track:2: the glasses orientation is given twice");
  CHECK(error_of("glasses 1 pos 0 0 0 smooth linear\n") ==
        "t.track:2: the glasses interpolation is given twice");
  CHECK(error_of("glasses 1 pos 0 0 0 cubic\n") ==
        "t.track:2: unexpected 'cubic' in the glasses waypoint (expected quat, ypr, linear or "
        "smooth)");
  CHECK(error_of("glasses 1 pos 0 0 nan\n") ==
        "t.track:2: expected a number for the glasses z position, got 'nan'");
}

TEST_CASE("tracksim script: button, trigger, noise, drop, hide, seed and loop errors") {
  CHECK(error_of("press 1 fire\n") ==
        "t.track:2: unknown button 'fire' (expected pull_out, cursor_up, push_in or cursor_down)");
  CHECK(error_of("press 1\n") ==
        "t.track:2: expected a button name after the press time, got the end of the line");
  CHECK(error_of("press 2 push_in\nrelease 1 push_in\n") ==
        "t.track:3: push_in event at 1 s comes before the previous one");
  CHECK(error_of("release 1 push_in now\n") ==
        "t.track:2: unexpected 'now' after the release event");
  CHECK(error_of("trigger 1 1.5\n") == "t.track:2: trigger value 1.5 is outside 0..1");
  CHECK(error_of("trigger 2 1\ntrigger 1 0\n") ==
        "t.track:3: trigger key at 1 s comes before the previous one");
  CHECK(error_of("noise\n") ==
        "t.track:2: expected 'tremor' or 'tracking' after noise, got the end of the line");
  CHECK(error_of("noise tremor 2 wobble 1\n") ==
        "t.track:2: expected 'tremor' or 'tracking' after noise, got 'wobble'");
  CHECK(error_of("noise tracking\n") ==
        "t.track:2: expected a number for the tracking amplitude in mm, got the end of the line");
  CHECK(error_of("noise tremor 200\n") ==
        "t.track:2: the tremor amplitude in mm 200 is outside 0..100");
  CHECK(error_of("drop head 0.1\n") ==
        "t.track:2: expected glasses, joystick or reply after drop, got 'head'");
  CHECK(error_of("drop reply 2\n") == "t.track:2: drop probability 2 is outside 0..1");
  CHECK(error_of("hide glasses 2 1\n") == "t.track:2: hide end 1 s is before its start 2 s");
  CHECK(error_of("seed -3\n") == "t.track:2: expected an unsigned integer seed, got '-3'");
  CHECK(error_of("loop 0\n") == "t.track:2: loop period 0 s is not in (0, 1e7]");
  ScriptLimits two;
  two.max_entries = 2;
  CHECK(TrackSimScript::parse("imc-tracksim-script 1\ntrigger 0 0\ntrigger 1 0\ntrigger 2 0\n",
                              "t.track", two)
            .error()
            .message() == "t.track:4: more than 2 timed entries");
}

TEST_CASE("tracksim script: poses at and between waypoints") {
  const TrackSimScript s = parse_ok(
      "glasses 1 pos 0 1 2 # comments and blank lines are ignored\n"
      "\n"
      "glasses 3 pos 2 1 -2 quat 0 0 1 0\n"
      "glasses 5 pos 4 3 -2 smooth\n"
      "glasses 5 pos 9 9 9 # a jump: the later waypoint wins from t = 5 on\n");
  auto at = [&](double t) { return *s.sample(t).frame.glasses; };
  CHECK(at(0).position == std::array<double, 3>{0, 1, 2});  // before the first: hold it
  CHECK(at(1) == TrackedPose{{0, 1, 2}, {1, 0, 0, 0}});
  CHECK(at(2).position == std::array<double, 3>{1, 1, 0});  // linear midpoint
  CHECK(at(3) == TrackedPose{{2, 1, -2}, {0, 0, 1, 0}});
  // smooth: u = 0.25 -> smoothstep 0.15625; the orientation is inherited and constant.
  CHECK(at(3.5).position == std::array<double, 3>{2.3125, 1.3125, -2});
  CHECK(at(3.5).rotation == std::array<double, 4>{0, 0, 1, 0});
  CHECK(at(5).position == std::array<double, 3>{9, 9, 9});
  CHECK(at(100).position == std::array<double, 3>{9, 9, 9});
  // Normalised lerp between identity and a half turn about y at u = 0.5.
  const auto mid = at(2).rotation;
  CHECK(mid[0] == doctest::Approx(std::sqrt(0.5)).epsilon(1e-15));
  CHECK(mid[2] == doctest::Approx(std::sqrt(0.5)).epsilon(1e-15));
  CHECK(mid[1] == 0.0);
  CHECK_FALSE(s.sample(2).frame.joystick);
  CHECK_FALSE(s.sample(2).frame.buttons);  // no joystick, no buttons: no joy markers
}

TEST_CASE("tracksim script: nlerp takes the shorter arc") {
  const TrackSimScript s =
      parse_ok("joystick 0 pos 0 0 0 quat 1 0 0 0\njoystick 1 pos 0 0 0 quat -1 0 0 0\n");
  const auto q = s.sample(0.5).frame.joystick->rotation;  // -1 is the same rotation as 1
  CHECK(q == std::array<double, 4>{1, 0, 0, 0});
}

TEST_CASE("tracksim script: yaw/pitch/roll in degrees, exact at quarter turns") {
  CHECK(ypr_degrees_to_quaternion(0, 0, 0) == std::array<double, 4>{1, 0, 0, 0});
  CHECK(ypr_degrees_to_quaternion(180, 0, 0) == std::array<double, 4>{0, 0, 1, 0});
  CHECK(ypr_degrees_to_quaternion(0, 180, 0) == std::array<double, 4>{0, 1, 0, 0});
  CHECK(ypr_degrees_to_quaternion(0, 0, -180) == std::array<double, 4>{0, 0, 0, -1});
  CHECK(ypr_degrees_to_quaternion(360, 0, 0) == std::array<double, 4>{-1, 0, 0, 0});
  // Against libm (allowed in a test, not in the simulator): within a few ulps.
  for (double yaw = -725.0; yaw <= 725.0; yaw += 17.25) {
    for (double pitch : {-89.0, -33.3, 0.0, 12.5, 90.0}) {
      const double roll = yaw * 0.37;
      const auto q = ypr_degrees_to_quaternion(yaw, pitch, roll);
      const double r = 3.14159265358979323846 / 360.0;
      const double cy = std::cos(yaw * r), sy = std::sin(yaw * r), cp = std::cos(pitch * r),
                   sp = std::sin(pitch * r), cr = std::cos(roll * r), sr = std::sin(roll * r);
      // q = (cy + sy j)(cp + sp i)(cr + sr k)
      const double w = cy * cp * cr + sy * sp * sr, x = cy * sp * cr + sy * cp * sr,
                   y = sy * cp * cr - cy * sp * sr, z = cy * cp * sr - sy * sp * cr;
      CHECK(std::fabs(q[0] - w) < 1e-14);
      CHECK(std::fabs(q[1] - x) < 1e-14);
      CHECK(std::fabs(q[2] - y) < 1e-14);
      CHECK(std::fabs(q[3] - z) < 1e-14);
    }
  }
}

TEST_CASE("tracksim script: buttons and the analog trigger over time") {
  const TrackSimScript s = parse_ok(
      "press 1 pull_out\nrelease 2 pull_out\npress 1.5 cursor_down\n"
      "trigger 1 0\ntrigger 3 1\ntrigger 4 0.25\n");
  auto b = [&](double t) { return *s.sample(t).frame.buttons; };
  CHECK(b(0.5) == JoystickButtons{0, false, false, false, false});
  CHECK(b(1) == JoystickButtons{0, true, false, false, false});
  CHECK(b(1.5) == JoystickButtons{0.25, true, false, false, true});
  CHECK(b(2) == JoystickButtons{0.5, false, false, false, true});
  CHECK(b(3.5).trigger == 0.625);
  CHECK(b(9).trigger == 0.25);
}

TEST_CASE("tracksim script: hidden spans, dropouts and loops") {
  const TrackSimScript s = parse_ok(
      "loop 10\nglasses 0 pos 0 1 0\nglasses 10 pos 10 1 0\njoystick 0 pos 1 1 1\n"
      "hide glasses 2 3\nhide reply 4 4.5\ndrop joystick 1\n");
  CHECK(s.duration_s() == 10);
  CHECK(s.sample(1.999).frame.glasses);
  CHECK_FALSE(s.sample(2).frame.glasses);
  CHECK(s.sample(3).frame.glasses);
  CHECK_FALSE(s.sample(12.5).frame.glasses);  // 12.5 wraps to 2.5
  CHECK(s.sample(4.25).skip_reply);
  CHECK_FALSE(s.sample(4.5).skip_reply);
  CHECK_FALSE(s.sample(7).frame.joystick);  // dropped with probability 1
  CHECK(s.sample(7).frame.buttons);         // the emulated buttons are still sent
  CHECK(s.sample(15).frame.glasses->position == std::array<double, 3>{5, 1, 0});
}

TEST_CASE("tracksim script: seeded noise is deterministic and bounded") {
  const std::string body =
      "noise tremor 3 tracking 1\nglasses 0 pos 0 1.7 0\njoystick 0 pos 0.2 1.3 -0.3\n";
  const TrackSimScript a = parse_ok("seed 5\n" + body);
  const TrackSimScript b = parse_ok("seed 5\n" + body);
  const TrackSimScript c = parse_ok("seed 6\n" + body);
  int differ = 0;
  for (int i = 0; i < 500; ++i) {
    const double t = i / 50.0;
    const auto fa = a.sample(t).frame, fb = b.sample(t).frame, fc = c.sample(t).frame;
    REQUIRE(fa == fb);
    if (!(fa == fc)) ++differ;
    CHECK(std::fabs(fa.glasses->position[1] - 1.7) <= 0.001);
    CHECK(std::fabs(fa.joystick->position[0] - 0.2) <= 0.004);  // 1 mm noise + 3 mm tremor
  }
  CHECK(differ == 500);
  // Tremor is smooth: 1 ms apart the wand moves far less than the 4 mm amplitude.
  const double p0 = a.sample(3.0).frame.joystick->position[2],
               p1 = a.sample(3.001).frame.joystick->position[2];
  CHECK(std::fabs(p1 - p0) < 0.0015);
}

TEST_CASE("tracksim script: dump lines are parseable replies at each tick") {
  const TrackSimScript s =
      parse_ok("glasses 0 pos 0 1.5 0\nglasses 1 pos 1 1.5 0\nhide reply 0.02 0.04\n");
  CHECK(dump_lines(s, 50, 4) ==
        "0 34 Target glasses [0,1.5,0][1,0,0,0]\n"
        "0.04 37 Target glasses [0.04,1.5,0][1,0,0,0]\n"  // 0.02 is hidden; 0.04 ends the span
        "0.06 37 Target glasses [0.06,1.5,0][1,0,0,0]\n");
}

TEST_CASE("tracksim script: the bundled default script") {
  auto r = TrackSimScript::parse(read_default_script(), "default.track");
  REQUIRE_MESSAGE(r.ok(), r.error());
  const TrackSimScript& s = r.value();
  CHECK(s.duration_s() == 24);
  std::size_t replies = 0, with_glasses = 0, triggered = 0;
  for (int i = 0; i < 24 * 50; ++i) {
    const SimSample x = s.sample(i / 50.0);
    if (x.skip_reply) continue;
    ++replies;
    auto line = write_reply(x.frame);
    REQUIRE(line.ok());
    auto back = parse_reply(line.value());
    REQUIRE(back.ok());
    CHECK(back.value() == x.frame);
    if (x.frame.glasses) {
      ++with_glasses;
      const auto& p = x.frame.glasses->position;
      CHECK(std::fabs(p[0]) < 1.65);
      CHECK(std::fabs(p[2] + 0.4) < 1.1);
      CHECK(p[1] > 1.6);
    }
    REQUIRE(x.frame.joystick);
    if (x.frame.buttons->trigger > 0.5) ++triggered;
  }
  CHECK(replies > 1190);
  CHECK(with_glasses < replies - 20);  // the hidden half second
  CHECK(triggered > 100);
  // Golden: the exact bytes of 10 s at 50 Hz (any change to the script, the noise or
  // the number formatting shows up here).
  CHECK(fnv1a(dump_lines(s, 50, 500)) == 4402716360974694096ull);
}
