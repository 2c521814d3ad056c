// The real joystick's adoption and mapping (master/gui/joystick.h) from recorded GLFW
// button/axis states, without hardware.
#include "master/gui/joystick.h"

#include <vector>

#include <doctest/doctest.h>

namespace imc::master::gui {
namespace {
JoystickState pad(std::vector<std::uint8_t> buttons, std::vector<float> axes = {0.0f, 0.0f},
                  std::string name = "pad") {
  return JoystickState{true, std::move(name), std::move(axes), std::move(buttons)};
}
}  // namespace

TEST_CASE("joystick: buttons and axes map to the emulated markers' fields") {
  auto b = map_joystick(pad({1, 0, 0, 0, 0}));
  CHECK(b.trigger == 1.0);
  CHECK_FALSE(b.pull_out);
  b = map_joystick(pad({0, 1, 0, 1, 0}));
  CHECK(b.trigger == 0.0);
  CHECK(b.pull_out);
  CHECK(b.push_in);
  CHECK_FALSE(b.cursor_up);
  CHECK(map_joystick(pad({0, 0, 1, 0, 0})).cursor_up);
  CHECK(map_joystick(pad({0, 0, 0, 0, 1})).cursor_down);
  // Stick y past the threshold: up (negative) / down (positive); inside: nothing.
  CHECK(map_joystick(pad({0, 0, 0, 0, 0}, {0.0f, -0.8f})).cursor_up);
  CHECK(map_joystick(pad({0, 0, 0, 0, 0}, {0.0f, 0.8f})).cursor_down);
  const auto idle = map_joystick(pad({0, 0, 0, 0, 0}, {0.0f, 0.3f}));
  CHECK_FALSE(idle.cursor_up);
  CHECK_FALSE(idle.cursor_down);
  // An analog trigger axis: -1 released .. +1 full.
  JoystickMapping m;
  m.trigger_axis = 2;
  m.trigger_dead_zone = 0.0f;
  CHECK(map_joystick(pad({0}, {0.0f, 0.0f, 0.0f}), m).trigger == doctest::Approx(0.5));
  CHECK(map_joystick(pad({0}, {0.0f, 0.0f, -1.0f}), m).trigger == 0.0);
  CHECK(map_joystick(pad({1}, {0.0f, 0.0f, -1.0f}), m).trigger == 1.0);
  // A joystick with fewer buttons than the mapping names: the rest read as released.
  const auto few = map_joystick(pad({0, 1}, {}));
  CHECK(few.pull_out);
  CHECK_FALSE(few.push_in);
  CHECK_FALSE(few.cursor_down);
}

TEST_CASE("joystick: the first joystick with a button pressed is adopted, until it disappears") {
  JoystickAdopter a;
  std::vector<JoystickState> slots(4);
  CHECK(a.update(slots) == JoystickAdopter::Event::none);
  CHECK_FALSE(a.buttons().has_value());
  // Two present, none pressed: nothing adopted yet (the info screen keeps asking).
  slots[1] = pad({0, 0, 0, 0, 0}, {0.0f, 0.0f}, "left pad");
  slots[2] = pad({0, 0, 0, 0, 0}, {0.0f, 0.0f}, "right pad");
  CHECK(a.update(slots) == JoystickAdopter::Event::none);
  CHECK_FALSE(a.adopted().has_value());
  // Slot 2 presses first: it is adopted, and its press is in this poll's buttons.
  slots[2].buttons[1] = 1;
  CHECK(a.update(slots) == JoystickAdopter::Event::adopted);
  CHECK(a.adopted() == std::optional<int>(2));
  CHECK(a.name() == "right pad");
  REQUIRE(a.buttons().has_value());
  CHECK(a.buttons()->pull_out);
  // The other joystick's buttons are ignored from now on.
  slots[2].buttons[1] = 0;
  slots[1].buttons[0] = 1;
  CHECK(a.update(slots) == JoystickAdopter::Event::none);
  CHECK(a.adopted() == std::optional<int>(2));
  CHECK(a.buttons()->trigger == 0.0);
  CHECK_FALSE(a.buttons()->pull_out);
  // Unplugged: lost; the same poll adopts slot 1, whose trigger is down.
  slots[2].present = false;
  CHECK(a.update(slots) == JoystickAdopter::Event::adopted);
  CHECK(a.adopted() == std::optional<int>(1));
  CHECK(a.buttons()->trigger == 1.0);
  slots[1].present = false;
  CHECK(a.update(slots) == JoystickAdopter::Event::lost);
  CHECK_FALSE(a.buttons().has_value());
}

TEST_CASE("joystick: the config's undo and redo buttons report each press once") {
  JoystickMapping m;  // config [joystick] defaults: undo 5, redo 6
  JoystickAdopter a(m);
  std::vector<JoystickState> slots{pad({0, 0, 0, 0, 0, 1, 0})};
  CHECK(a.update(slots) == JoystickAdopter::Event::adopted);
  CHECK_FALSE(a.undo_pressed());  // the adopting press only picks the joystick
  slots[0].buttons[5] = 0;
  CHECK(a.update(slots) == JoystickAdopter::Event::none);
  CHECK_FALSE(a.undo_pressed());
  slots[0].buttons[5] = 1;
  a.update(slots);
  CHECK(a.undo_pressed());
  CHECK_FALSE(a.redo_pressed());
  a.update(slots);  // held: no second press
  CHECK_FALSE(a.undo_pressed());
  slots[0].buttons[5] = 0;
  slots[0].buttons[6] = 1;
  a.update(slots);
  CHECK(a.redo_pressed());
  CHECK_FALSE(a.buttons()->trigger > 0.0);  // not one of the five markers' buttons
  m.undo_button = -1;                       // none
  JoystickAdopter off(m);
  slots[0].buttons = {1, 0, 0, 0, 0, 1, 0};
  off.update(slots);
  slots[0].buttons[5] = 0;
  off.update(slots);
  slots[0].buttons[5] = 1;
  off.update(slots);
  CHECK_FALSE(off.undo_pressed());
}

}  // namespace imc::master::gui

namespace imc::master::gui {

namespace {
// One recorded state per row: buttons and axes as GLFW polled them.
struct Row {
  std::vector<std::uint8_t> buttons;
  std::vector<float> axes;
};
}  // namespace

TEST_CASE("joystick: the analog trigger's dead zone reads as released, the rest rescaled") {
  JoystickMapping m;
  m.trigger_axis = 2;  // dead zone 0.05 (the config's default)
  const std::vector<std::pair<float, double>> rows = {{-1.0f, 0.0},         {-0.95f, 0.0},
                                                      {-0.8f, 0.05 / 0.95}, {0.0f, 0.45 / 0.95},
                                                      {1.0f, 1.0},          {1.5f, 1.0}};
  for (const auto& [axis, want] : rows) {
    CAPTURE(axis);
    CHECK(map_joystick(pad({0}, {0.0f, 0.0f, axis}), m).trigger == doctest::Approx(want));
  }
  // A resting trigger just off its end does not press; half travel does.
  CHECK_FALSE(map_joystick(pad({0}, {0.0f, 0.0f, -0.92f}), m).trigger > 0.0);
}

TEST_CASE("joystick: a remapped joystick drives each control from its own button or axis") {
  // A pad whose trigger is axis 5 and whose buttons are in another order, cursor size
  // on axis 3 with a 0.7 threshold, no digital trigger.
  JoystickMapping m;
  m.trigger_button = -1;
  m.trigger_axis = 5;
  m.trigger_dead_zone = 0.1f;
  m.pull_out_button = 7;
  m.push_in_button = 6;
  m.cursor_up_button = -1;
  m.cursor_down_button = -1;
  m.cursor_axis = 3;
  m.axis_threshold = 0.7f;
  const std::vector<Row> recorded = {
      {{1, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, -1}},      // old trigger button: nothing
      {{0, 0, 0, 0, 0, 0, 0, 1}, {0, 0, 0, 0, 0, -1}},      // pull out
      {{0, 0, 0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, -1}},      // push in
      {{0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, -0.8f, 0, -1}},  // cursor up
      {{0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0.6f, 0, -1}},   // inside the threshold
      {{0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0.75f, 0, 1}},   // cursor down, full trigger
  };
  std::vector<protocol::JoystickButtons> got;
  for (const Row& r : recorded) got.push_back(map_joystick(pad(r.buttons, r.axes), m));
  CHECK(got[0] == protocol::JoystickButtons{});
  CHECK(got[1].pull_out);
  CHECK_FALSE(got[1].push_in);
  CHECK(got[2].push_in);
  CHECK(got[3].cursor_up);
  CHECK_FALSE(got[4].cursor_up);
  CHECK_FALSE(got[4].cursor_down);
  CHECK(got[5].cursor_down);
  CHECK(got[5].trigger == 1.0);
  // The adopter applies the same mapping, and undo / redo stay separate presses.
  m.undo_button = 2;
  JoystickAdopter a(m);
  const std::vector<JoystickState> adopt = {pad({0, 0, 0, 0, 0, 0, 0, 1}, {0, 0, 0, 0, 0, -1})};
  CHECK(a.update(adopt) == JoystickAdopter::Event::adopted);
  REQUIRE(a.buttons().has_value());
  CHECK(a.buttons()->pull_out);
  const std::vector<JoystickState> undo = {pad({0, 0, 1, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, -1})};
  (void)a.update(undo);
  CHECK(a.undo_pressed());
  CHECK(*a.buttons() == protocol::JoystickButtons{});
}

}  // namespace imc::master::gui
