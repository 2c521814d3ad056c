#include "master/gui/joystick.h"

#include <GLFW/glfw3.h>

#include <algorithm>

namespace imc::master::gui {

namespace {
bool pressed(const JoystickState& s, int index) {
  return index >= 0 && static_cast<std::size_t>(index) < s.buttons.size() && s.buttons[index] != 0;
}
float axis(const JoystickState& s, int index) {
  return index >= 0 && static_cast<std::size_t>(index) < s.axes.size() ? s.axes[index] : 0.0f;
}
}  // namespace

protocol::JoystickButtons map_joystick(const JoystickState& s, const JoystickMapping& m) {
  protocol::JoystickButtons b;
  double trigger = pressed(s, m.trigger_button) ? 1.0 : 0.0;
  if (m.trigger_axis >= 0 && static_cast<std::size_t>(m.trigger_axis) < s.axes.size()) {
    const double a = std::clamp(static_cast<double>(axis(s, m.trigger_axis)), -1.0, 1.0);
    const double travel = (a + 1.0) / 2.0;
    const double dz = std::clamp(static_cast<double>(m.trigger_dead_zone), 0.0, 0.99);
    trigger = std::max(trigger, travel <= dz ? 0.0 : (travel - dz) / (1.0 - dz));
  }
  b.trigger = trigger;
  b.pull_out = pressed(s, m.pull_out_button);
  b.push_in = pressed(s, m.push_in_button);
  const float y = axis(s, m.cursor_axis);
  b.cursor_up = pressed(s, m.cursor_up_button) || (m.cursor_axis >= 0 && y < -m.axis_threshold);
  b.cursor_down = pressed(s, m.cursor_down_button) || (m.cursor_axis >= 0 && y > m.axis_threshold);
  return b;
}

bool any_button(const JoystickState& s) {
  return std::any_of(s.buttons.begin(), s.buttons.end(), [](std::uint8_t v) { return v != 0; });
}

JoystickAdopter::Event JoystickAdopter::update(std::span<const JoystickState> slots) {
  Event event = Event::none;
  if (slot_ && (static_cast<std::size_t>(*slot_) >= slots.size() || !slots[*slot_].present)) {
    slot_.reset();
    name_.clear();
    event = Event::lost;
  }
  if (!slot_) {
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (slots[i].present && any_button(slots[i])) {
        slot_ = static_cast<int>(i);
        name_ = slots[i].name;
        event = Event::adopted;
        break;
      }
    }
  }
  const bool undo = slot_ && pressed(slots[*slot_], mapping_.undo_button);
  const bool redo = slot_ && pressed(slots[*slot_], mapping_.redo_button);
  // The adopting press does not count: it only picks the joystick.
  undo_pressed_ = undo && !undo_held_ && event != Event::adopted;
  redo_pressed_ = redo && !redo_held_ && event != Event::adopted;
  undo_held_ = undo;
  redo_held_ = redo;
  if (slot_) {
    buttons_ = map_joystick(slots[*slot_], mapping_);
  } else {
    buttons_.reset();
  }
  return event;
}

std::vector<JoystickState> poll_glfw_joysticks() {
  std::vector<JoystickState> out(GLFW_JOYSTICK_LAST + 1);
  for (int j = GLFW_JOYSTICK_1; j <= GLFW_JOYSTICK_LAST; ++j) {
    JoystickState& s = out[j];
    s.present = glfwJoystickPresent(j) == GLFW_TRUE;
    if (!s.present) continue;
    const char* name = glfwGetJoystickName(j);
    s.name = name != nullptr ? name : "";
    int n = 0;
    const float* axes = glfwGetJoystickAxes(j, &n);
    if (axes != nullptr) s.axes.assign(axes, axes + n);
    const unsigned char* buttons = glfwGetJoystickButtons(j, &n);
    if (buttons != nullptr) s.buttons.assign(buttons, buttons + n);
  }
  return out;
}

}  // namespace imc::master::gui
