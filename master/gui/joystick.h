// The real joystick (DESIGN.md §6, thesis §4.1): GLFW's joystick slots are polled each
// frame; the first joystick (lowest slot) whose button is pressed while none is adopted
// becomes the one, until it disappears. Its axes and buttons map to the same input
// frame fields the emulation markers feed (trigger, pull out, cursor up, push in,
// cursor down). The adoption and the mapping are pure functions of the polled states,
// so tests replay recorded button/axis states without hardware; only
// poll_glfw_joysticks() touches GLFW. The master turns the mapped buttons into the
// joystick markers of the tick's tracking line, so input frames keep the tick's
// timestamp and the capture replays them (DESIGN.md §4).
// Not on the replicated path.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "protocol/tracking.h"

namespace imc::master::gui {

// One joystick slot as polled (GLFW: axes in [-1, 1], buttons 0/1).
struct JoystickState {
  bool present = false;
  std::string name;
  std::vector<float> axes;
  std::vector<std::uint8_t> buttons;
};

// Which controls feed which input. A button index past the joystick's count, or an axis
// of -1, reads as released.
struct JoystickMapping {
  int trigger_button = 0;  // digital trigger: full strength while pressed
  int trigger_axis = -1;   // analog trigger axis (-1 released .. +1 full), if any
  // The analog trigger's travel (0..1) up to this reads as 0; the rest is rescaled to
  // 0..1, so a trigger resting slightly off its end paints nothing.
  float trigger_dead_zone = 0.05f;
  int pull_out_button = 1;
  int cursor_up_button = 2;
  int push_in_button = 3;
  int cursor_down_button = 4;
  int cursor_axis = 1;  // stick y: below -threshold = cursor up, above = cursor down
  float axis_threshold = 0.5f;
  // Config [joystick]: buttons past the thesis' five that work the undo / redo tools
  // (a press is MasterCore::use_tool, an operator input the capture records); -1: none.
  int undo_button = 5;
  int redo_button = 6;
};

// The buttons of one joystick state under `mapping`. The trigger is the larger of the
// digital button (1 when pressed) and the analog axis past its dead zone.
protocol::JoystickButtons map_joystick(const JoystickState& state,
                                       const JoystickMapping& mapping = {});

// True when any of the joystick's buttons is pressed.
bool any_button(const JoystickState& state);

class JoystickAdopter {
 public:
  enum class Event : std::uint8_t { none, adopted, lost };
  explicit JoystickAdopter(JoystickMapping mapping = {}) : mapping_(mapping) {}
  // One poll of every slot (index = slot). Adopts the lowest slot with a button pressed
  // when none is adopted; loses the adopted one when its slot is no longer present.
  Event update(std::span<const JoystickState> slots);
  std::optional<int> adopted() const { return slot_; }
  const std::string& name() const { return name_; }
  // The adopted joystick's buttons in the last update (nullopt: none adopted).
  const std::optional<protocol::JoystickButtons>& buttons() const { return buttons_; }
  // Whether the last update saw the undo / redo button go down (not while held).
  bool undo_pressed() const { return undo_pressed_; }
  bool redo_pressed() const { return redo_pressed_; }

 private:
  JoystickMapping mapping_;
  std::optional<int> slot_;
  std::string name_;
  std::optional<protocol::JoystickButtons> buttons_;
  bool undo_held_ = false, redo_held_ = false;
  bool undo_pressed_ = false, redo_pressed_ = false;
};

// The GLFW joystick slots (GLFW_JOYSTICK_1 .. _LAST); needs glfwInit (a GlContext).
std::vector<JoystickState> poll_glfw_joysticks();

}  // namespace imc::master::gui
