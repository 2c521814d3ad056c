// DTrack's room and devices onto IMC's tracking frame: the transform, the body and
// Flystick choice, the button mapping, and the inverse imc-tracksim uses.
#include "protocol/dtrack_room.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace imc::protocol;

namespace {

// ART's usual room calibration: x right, y towards the front wall, z up. IMC's room:
// x right, y up, z towards the user; so IMC x = x, IMC y = z, IMC z = -y.
DtrackMapping z_up() {
  DtrackMapping m;
  m.rotation = {1, 0, 0, 0, 0, 1, 0, -1, 0};
  return m;
}

DtrackBody body(std::uint32_t id, double quality, DtrackVec3 mm,
                DtrackRotation r = kDtrackIdentity) {
  DtrackBody b;
  b.id = id;
  b.quality = quality;
  b.position_mm = mm;
  b.rotation = r;
  return b;
}

DtrackFlystick flystick(std::uint32_t id, double quality, std::uint32_t buttons,
                        std::vector<double> axes = {0.0, 0.0}) {
  DtrackFlystick f;
  f.id = id;
  f.quality = quality;
  f.button_count = 6;
  f.button_words = {buttons};
  f.position_mm = {200, 1300, 0};
  f.joystick = std::move(axes);
  return f;
}

void check_near(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  for (int i = 0; i < 3; ++i) CHECK(a[i] == doctest::Approx(b[i]).epsilon(1e-12));
}

}  // namespace

TEST_CASE("dtrack room: millimetres to metres, identity and a z-up calibration") {
  auto p = dtrack_pose_to_room(DtrackMapping{}, {1000, 1700, -500}, kDtrackIdentity);
  REQUIRE(p);
  CHECK(p->position == std::array<double, 3>{1.0, 1.7, -0.5});
  CHECK(p->rotation == std::array<double, 4>{1, 0, 0, 0});

  DtrackMapping m = z_up();
  m.translation_m = {0.0, 0.0, 0.5};
  auto q = dtrack_pose_to_room(m, {100, 2000, 1700}, kDtrackIdentity);
  REQUIRE(q);
  check_near(q->position, {0.1, 1.7, -1.5});
  // The body's axes are DTrack's: its z (up) is IMC's y. As a rotation of IMC's frame
  // that is -90 degrees about x: (cos 45, -sin 45, 0, 0).
  CHECK(q->rotation[0] == doctest::Approx(std::sqrt(0.5)));
  CHECK(q->rotation[1] == doctest::Approx(-std::sqrt(0.5)));
  CHECK(q->rotation[2] == doctest::Approx(0.0));
  CHECK(q->rotation[3] == doctest::Approx(0.0));
}

TEST_CASE("dtrack room: a body turned 90 degrees about DTrack's up turns about IMC's y") {
  // Rz(90): x -> y, y -> -x. Column by column: (0 1 0), (-1 0 0), (0 0 1).
  const DtrackRotation rz90 = {0, 1, 0, -1, 0, 0, 0, 0, 1};
  DtrackMapping m = z_up();
  auto p = dtrack_pose_to_room(m, {0, 0, 0}, rz90);
  REQUIRE(p);
  // The room rotation is M * Rz(90): applied to the body's x axis (1,0,0) it gives
  // M * (0,1,0) = (0,0,-1): the body's x points at the front wall.
  const auto& q = p->rotation;
  const double xz = 2.0 * (q[1] * q[3] - q[0] * q[2]);  // third row, first column
  const double xx = 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]);
  CHECK(xx == doctest::Approx(0.0));
  CHECK(xz == doctest::Approx(-1.0));
  CHECK(q[0] >= 0.0);
}

TEST_CASE("dtrack room: room -> dtrack -> room is the identity (to rounding)") {
  const DtrackMapping m = [] {
    DtrackMapping z = z_up();
    z.translation_m = {0.3, -0.1, 1.2};
    return z;
  }();
  const double h = std::sqrt(0.5);
  for (const auto& rot : std::vector<std::array<double, 4>>{
           {1, 0, 0, 0}, {h, 0, h, 0}, {0.5, 0.5, -0.5, 0.5}, {0, 0, 0, 1}, {0.1, 0.7, 0.1, 0.7}}) {
    TrackedPose pose;
    pose.position = {0.25, 1.6, -0.75};
    const double n =
        std::sqrt(rot[0] * rot[0] + rot[1] * rot[1] + rot[2] * rot[2] + rot[3] * rot[3]);
    pose.rotation = {rot[0] / n, rot[1] / n, rot[2] / n, rot[3] / n};
    DtrackVec3 mm{};
    DtrackRotation r{};
    room_pose_to_dtrack(m, pose, mm, r);
    auto back = dtrack_pose_to_room(m, mm, r);
    REQUIRE(back);
    check_near(back->position, pose.position);
    // The same rotation: q or -q (the writer keeps w >= 0).
    const double sign =
        back->rotation[0] * pose.rotation[0] + back->rotation[1] * pose.rotation[1] +
                    back->rotation[2] * pose.rotation[2] + back->rotation[3] * pose.rotation[3] <
                0.0
            ? -1.0
            : 1.0;
    for (int i = 0; i < 4; ++i)
      CHECK(sign * back->rotation[i] == doctest::Approx(pose.rotation[i]).epsilon(1e-12));
  }
}

TEST_CASE("dtrack room: the angles DTrack sends beside its matrix") {
  // From a real DTrack2 datagram: angles 135.5743 5.7618 -3.3069 with this matrix.
  const DtrackRotation r = {0.993291, 0.111352, 0.031199,  0.057393, -0.708916,
                            0.702954, 0.100393, -0.696447, -0.710551};
  const DtrackVec3 a = dtrack_angles_deg(r);
  CHECK(a[0] == doctest::Approx(135.5743).epsilon(1e-5));
  CHECK(a[1] == doctest::Approx(5.7618).epsilon(1e-4));
  CHECK(a[2] == doctest::Approx(-3.3069).epsilon(1e-4));
}

TEST_CASE("dtrack room: not a rotation is refused; the check's tolerance") {
  CHECK(is_rotation_matrix({1, 0, 0, 0, 1, 0, 0, 0, 1}, 1e-9));
  CHECK_FALSE(is_rotation_matrix({1, 0, 0, 0, 1, 0, 0, 0, -1}, 1e-3));  // a reflection
  CHECK_FALSE(is_rotation_matrix({2, 0, 0, 0, 1, 0, 0, 0, 1}, 1e-3));
  CHECK(is_rotation_matrix({1.0005, 0, 0, 0, 1, 0, 0, 0, 1}, 1e-2));
  const DtrackRotation zeros{};  // what DTrack sends for an untracked pose
  CHECK_FALSE(dtrack_pose_to_room(DtrackMapping{}, {0, 0, 0}, zeros));
}

TEST_CASE("dtrack room: head, wand and buttons of a frame") {
  DtrackFrame f;
  f.bodies = std::vector<DtrackBody>{body(0, 1.0, {500, 0, 0}), body(3, 0.8, {0, 1700, 300})};
  f.flysticks = DtrackFlysticks{2, {flystick(0, 1.0, 0), flystick(1, 0.9, 0b11011)}};
  DtrackMapping m;
  m.head_body = 3;
  m.wand_flystick = 1;
  DtrackMapNotes notes;
  const TrackingFrame t = dtrack_to_tracking(m, f, &notes);
  REQUIRE(t.glasses);
  check_near(t.glasses->position, {0.0, 1.7, 0.3});
  REQUIRE(t.joystick);
  check_near(t.joystick->position, {0.2, 1.3, 0.0});
  REQUIRE(t.buttons);
  // Bits 0 1 3 4: trigger, pull out, push in, cursor down; not bit 2 (cursor up).
  CHECK(*t.buttons == JoystickButtons{1.0, true, false, true, true});
  CHECK_FALSE(t.id);
  CHECK(t.other_targets.empty());
  CHECK_FALSE(notes.head_untracked);
  CHECK_FALSE(notes.wand_untracked);

  // Quality -1: left out (the master holds the last pose); the wand's buttons still count.
  f.bodies = std::vector<DtrackBody>{body(3, -1.0, {0, 0, 0}, DtrackRotation{})};
  f.flysticks = DtrackFlysticks{2, {flystick(1, -1.0, 0b1)}};
  const TrackingFrame u = dtrack_to_tracking(m, f, &notes);
  CHECK_FALSE(u.glasses);
  CHECK_FALSE(u.joystick);
  REQUIRE(u.buttons);
  CHECK(u.buttons->trigger == 1.0);
  CHECK(notes.head_untracked);
  CHECK(notes.wand_untracked);
  CHECK_FALSE(notes.bad_rotation);

  // Absent: the same, and no buttons at all.
  const TrackingFrame none = dtrack_to_tracking(m, DtrackFrame{}, &notes);
  CHECK(none == TrackingFrame{});
  CHECK(notes.head_untracked);

  // A tracked body whose matrix is not a rotation is left out and noted.
  f.bodies = std::vector<DtrackBody>{body(3, 1.0, {0, 0, 0}, DtrackRotation{})};
  (void)dtrack_to_tracking(m, f, &notes);
  CHECK(notes.bad_rotation);
  CHECK(notes.head_untracked);
}

TEST_CASE("dtrack room: configured button indices and the cursor axis") {
  DtrackMapping m;
  m.buttons = DtrackButtonMap{5, -1, 1, 2, -1};
  m.cursor_axis = 1;
  DtrackFrame f;
  f.flysticks = DtrackFlysticks{1, {flystick(0, 1.0, 0b100001, {0.0, -0.9})}};
  const TrackingFrame t = dtrack_to_tracking(m, f);
  REQUIRE(t.buttons);
  // Buttons 0 and 5 pressed: 5 is the trigger, 0 is mapped to nothing; the axis down.
  CHECK(*t.buttons == JoystickButtons{1.0, false, false, false, true});
  f.flysticks->sticks[0].button_words = {0b110};
  f.flysticks->sticks[0].joystick = {0.0, 0.7};
  CHECK(*dtrack_to_tracking(m, f).buttons == JoystickButtons{0.0, false, true, true, false});
  // An axis index beyond the Flystick's axes reads as centred.
  m.cursor_axis = 5;
  CHECK(*dtrack_to_tracking(m, f).buttons == JoystickButtons{0.0, false, true, true, false});
}

TEST_CASE("dtrack room: tracking_to_dtrack writes what dtrack_to_tracking reads back") {
  DtrackMapping m = z_up();
  m.head_body = 2;
  m.wand_flystick = 1;
  m.cursor_axis = 0;
  TrackingFrame t;
  t.glasses = TrackedPose{{0.1, 1.7, 0.5}, {1, 0, 0, 0}};
  t.joystick = TrackedPose{{0.3, 1.2, 0.1}, {0.5, 0.5, 0.5, 0.5}};
  t.buttons = JoystickButtons{0.8, false, true, true, false};
  const DtrackFrame d = tracking_to_dtrack(m, t, 41, 12.5);
  CHECK(d.frame_counter == 41u);
  CHECK(d.timestamp_s == 12.5);
  CHECK(d.calibrated_bodies == 5u);
  REQUIRE(d.flysticks);
  CHECK(d.flysticks->sticks.size() == 2);
  CHECK(d.flysticks->sticks[0].quality == -1.0);
  CHECK(d.flysticks->sticks[1].joystick == std::vector<double>{1.0, 0.0});
  REQUIRE(d.bodies);
  CHECK(d.bodies->at(0).id == 2);
  REQUIRE(d.bodies->at(0).angles_deg);

  auto written = write_dtrack(d);
  REQUIRE(written.ok());
  auto parsed = parse_dtrack(written.value());
  REQUIRE(parsed.ok());
  CHECK(parsed->skipped_lines.empty());
  const TrackingFrame back = dtrack_to_tracking(m, parsed->frame);
  REQUIRE(back.glasses);
  REQUIRE(back.joystick);
  check_near(back.glasses->position, t.glasses->position);
  check_near(back.joystick->position, t.joystick->position);
  for (int i = 0; i < 4; ++i)
    CHECK(back.joystick->rotation[i] == doctest::Approx(t.joystick->rotation[i]).epsilon(1e-12));
  CHECK(*back.buttons == JoystickButtons{1.0, false, true, true, false});

  // No glasses, no wand pose: both sent untracked (quality -1), the buttons still sent.
  const DtrackFrame u = tracking_to_dtrack(m, TrackingFrame{}, 42, 12.52);
  CHECK(u.bodies->at(0).quality == -1.0);
  CHECK(u.flysticks->sticks[1].quality == -1.0);
  const TrackingFrame ub = dtrack_to_tracking(m, u);
  CHECK_FALSE(ub.glasses);
  CHECK_FALSE(ub.joystick);
  CHECK(*ub.buttons == JoystickButtons{});
}
