#include "master/gui/test_hooks.h"

// Only the key codes: no GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace imc::master::gui {

namespace {

// "FRAME:" and the rest of one item, or nullopt when it does not start so.
std::optional<std::pair<std::uint64_t, std::string>> frame_item(const std::string& item) {
  const auto colon = item.find(':');
  if (colon == std::string::npos) return std::nullopt;
  char* end = nullptr;
  const unsigned long long frame = std::strtoull(item.c_str(), &end, 10);
  if (end != item.c_str() + colon) return std::nullopt;
  return std::pair<std::uint64_t, std::string>{frame, item.substr(colon + 1)};
}

int key_code(const std::string& key) {
  if (key == "c") return GLFW_KEY_C;
  if (key == "p") return GLFW_KEY_P;
  if (key == "m") return GLFW_KEY_M;
  if (key == "d") return GLFW_KEY_D;
  if (key == "t") return GLFW_KEY_T;
  if (key == "F10") return GLFW_KEY_F10;
  if (key == "Escape") return GLFW_KEY_ESCAPE;
  if (key == "ctrl+z") return GLFW_KEY_Z | kCtrlKey;
  if (key == "ctrl+y") return GLFW_KEY_Y | kCtrlKey;
  return -1;
}

bool known_action(const std::string& action) {
  return action == "pipes" || action == "landscape" || action == "blob" || action == "save" ||
         action == "save_reduced" || action == "reset" || action == "undo" || action == "redo" ||
         action == "debug" || (action.rfind("chat=", 0) == 0 && action.size() > 5);
}

base::Error bad_item(const std::string& item, const char* expected) {
  return base::Error{base::ErrorKind::syntax, "'" + item + "'", {}, expected};
}

}  // namespace

base::Result<std::vector<std::pair<std::uint64_t, int>>> parse_test_keys(const std::string& text) {
  std::vector<std::pair<std::uint64_t, int>> out;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto parsed = frame_item(item);
    const int code = parsed ? key_code(parsed->second) : -1;
    if (code < 0) {
      return bad_item(item,
                      "expected FRAME:KEY with KEY one of c p m d t F10 Escape ctrl+z ctrl+y");
    }
    out.emplace_back(parsed->first, code);
  }
  return out;
}

base::Result<std::vector<std::pair<std::uint64_t, std::string>>> parse_test_gui(
    const std::string& text) {
  std::vector<std::pair<std::uint64_t, std::string>> out;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    auto parsed = frame_item(item);
    if (!parsed || !known_action(parsed->second)) {
      return bad_item(item,
                      "expected FRAME:ACTION with ACTION one of pipes landscape blob save "
                      "save_reduced reset undo redo debug chat=TEXT");
    }
    out.push_back(std::move(*parsed));
  }
  return out;
}

base::Result<std::vector<JoystickState>> read_joystick_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) return base::Error{base::ErrorKind::io, path, {}, "cannot open"};
  std::vector<JoystickState> out;
  std::string line;
  std::uint64_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    auto bad = [&](std::string what) {
      return base::Error{base::ErrorKind::syntax, path, base::at_line(number), std::move(what)};
    };
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    long frames = 0;
    if (!(words >> frames)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      return bad("expected FRAMES b0 b1 ... [axes a0 ...]");
    }
    if (frames < 1 || frames > 100000) return bad("FRAMES must be 1..100000");
    JoystickState s;
    s.present = true;
    s.name = "test joystick";
    std::string word;
    bool axes = false;
    while (words >> word) {
      if (word == "axes") {
        axes = true;
        continue;
      }
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end != '\0' ||
          (axes ? !(v >= -1.0 && v <= 1.0) : !(v == 0.0 || v == 1.0))) {
        return bad("'" + word + "' is not " +
                   (axes ? "an axis value in -1..1" : "a button state 0 or 1"));
      }
      if (axes)
        s.axes.push_back(static_cast<float>(v));
      else
        s.buttons.push_back(v == 1.0 ? 1 : 0);
    }
    for (long i = 0; i < frames; ++i) out.push_back(s);
  }
  if (out.empty()) return base::Error{base::ErrorKind::syntax, path, {}, "no joystick states"};
  return out;
}

std::optional<render::GuiCommand> play_test_gui(const std::string& action, render::MasterGui& gui,
                                                const render::MasterGuiState& state) {
  if (action.rfind("chat=", 0) == 0) {
    gui.set_chat_text(action.substr(5));
    return gui.submit_chat();
  }
  using render::GuiButton;
  const GuiButton b = action == "pipes"          ? GuiButton::pipes
                      : action == "landscape"    ? GuiButton::landscape
                      : action == "blob"         ? GuiButton::blob
                      : action == "save"         ? GuiButton::save_mesh
                      : action == "save_reduced" ? GuiButton::save_reduced
                      : action == "reset"        ? GuiButton::reset_mesh
                      : action == "undo"         ? GuiButton::undo
                      : action == "redo"         ? GuiButton::redo
                                                 : GuiButton::debug_mesh;
  return gui.press(b, state);
}

}  // namespace imc::master::gui
