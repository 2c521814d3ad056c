// Test-only input of the master window, for the end-to-end tests (imc-master
// --test-joystick, --test-keys, --test-gui): scripted joystick states, key presses and
// GUI actions at given frame numbers, and their parsers. Kept out of the window's own
// header; MasterWindow only plays what it is given (MasterWindowOptions::test).
// Plain values; not on the replicated path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "master/gui/joystick.h"
#include "render/master_gui.h"

namespace imc::master::gui {

// A key pressed with Ctrl held: its GLFW key code with this bit (the window's key list
// and --test-keys alike; Ctrl+Z undo, Ctrl+Y redo).
inline constexpr int kCtrlKey = 1 << 16;

struct TestInput {
  // Joystick slot 0's state for each frame (the last one held) instead of GLFW's
  // joysticks; non-empty means a joystick is present from the start.
  std::vector<JoystickState> joystick;
  // (frame, GLFW key code) presses injected as if typed, in frame order.
  std::vector<std::pair<std::uint64_t, int>> keys;
  // (frame, action) GUI inputs as if the button was clicked or the chat line sent
  // (MasterGui::press / submit_chat; the mouse hit-test is not exercised), in frame order.
  std::vector<std::pair<std::uint64_t, std::string>> gui;
  [[nodiscard]] bool empty() const { return joystick.empty() && keys.empty() && gui.empty(); }
};

// "FRAME:KEY,..." with KEY one of c p m d t F10 Escape ctrl+z ctrl+y (e.g. "5:c,9:p");
// the error names the item: "'x:c': expected FRAME:KEY with KEY one of c p m d t F10
// Escape ctrl+z ctrl+y".
[[nodiscard]] base::Result<std::vector<std::pair<std::uint64_t, int>>> parse_test_keys(
    const std::string& text);

// "FRAME:ACTION,..." with ACTION one of pipes landscape blob save save_reduced
// reset undo redo debug
// or chat=TEXT (TEXT without commas); the error names the item.
[[nodiscard]] base::Result<std::vector<std::pair<std::uint64_t, std::string>>> parse_test_gui(
    const std::string& text);

// The `--test-joystick FILE` script: lines `FRAMES b0 b1 ... [axes a0 a1 ...]` (buttons
// 0/1, axes -1..1), each held for FRAMES frames; '#' comments. Errors name FILE:LINE.
[[nodiscard]] base::Result<std::vector<JoystickState>> read_joystick_script(
    const std::string& path);

// What a parsed --test-gui action does to the GUI: a button press or a chat line sent.
[[nodiscard]] std::optional<render::GuiCommand> play_test_gui(const std::string& action,
                                                              render::MasterGui& gui,
                                                              const render::MasterGuiState& state);

}  // namespace imc::master::gui
