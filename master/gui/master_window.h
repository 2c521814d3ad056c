// The master's window (docs/render.md "How the programs use it"): the user's view (a
// camera at the tracked glasses; C toggles a fixed camera view of the room) drawn with
// the same renderer as the replicas, the Dear ImGui master GUI over it (menus, chat,
// info bar fed with the master's real figures), the audio cues at the wand (a click
// when an action starts, a chime on tool selection) and the real joystick through
// GLFW. Each GuiCommand maps to the master's commands through map_gui_command; the
// program executes them. Reads the Scene only. One thread (the master's io thread).
// Not on the replicated path.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/config.h"
#include "master/gui/gui_commands.h"
#include "master/gui/joystick.h"
#include "master/input_frame.h"
#include "master/master_core.h"
#include "protocol/tracking.h"
#include "render/master_gui.h"

namespace imc::master::gui {

struct MasterWindowOptions {
  int width = 1024;
  int height = 768;
  int x = -1, y = -1;     // placement when >= 0
  bool decorated = true;  // false in the joined layout of `scripts/launch full`
  bool gui = true;        // the ImGui overlay
  bool audio = true;      // open the sound device (config [audio] enabled)
  float volume = 0.8f;
  bool joystick = true;                // poll GLFW joysticks
  JoystickMapping joystick_mapping;    // config [joystick]: its undo / redo buttons
  std::string screenshot_dir = ".";    // where the screenshot hotkey / menu writes
  std::string final_screenshot;        // at exit: the last frame with the GUI (PNG)
  std::string final_scene_screenshot;  // at exit: the same frame without the GUI (PNG)
  // Test-only: joystick slot 0's state for each frame (the last one held) instead of
  // GLFW's joysticks; non-empty means a joystick is present from the start.
  std::vector<JoystickState> test_joystick;
  // Test-only: (frame, GLFW key code) presses injected as if typed, in frame order.
  std::vector<std::pair<std::uint64_t, int>> test_keys;
  // Test-only: (frame, action) GUI inputs as if the button was clicked or the chat line
  // sent (MasterGui::press / submit_chat; the mouse hit-test is not exercised), in
  // frame order.
  std::vector<std::pair<std::uint64_t, std::string>> test_gui;
};

// Test-only: "FRAME:ACTION,..." with ACTION one of pipes landscape blob save reset undo
// redo debug or chat=TEXT (TEXT without commas); nullopt with `error` set when malformed.
std::optional<std::vector<std::pair<std::uint64_t, std::string>>> parse_test_gui(
    const std::string& text, std::string* error);

// Test-only: "FRAME:KEY,..." with KEY one of c p m d t F10 Escape ctrl+z ctrl+y (e.g.
// "5:c,9:p"); nullopt with `error` set when malformed.
std::optional<std::vector<std::pair<std::uint64_t, int>>> parse_test_keys(const std::string& text,
                                                                          std::string* error);

// Test-only: the `--test-joystick FILE` script: lines `FRAMES b0 b1 ... [axes a0 a1 ...]`
// (buttons 0/1, axes -1..1), each held for FRAMES frames; '#' comments. Errors name
// FILE:LINE.
struct JoystickScript {
  std::vector<JoystickState> frames;
  std::string error;
};
JoystickScript read_joystick_script(const std::string& path);

// What the master program passes each frame (its network figures: master/net stays
// out of the GUI layer).
struct MasterFrame {
  const MasterCore* core = nullptr;
  const InputFrame* input = nullptr;
  std::uint64_t tx_bytes = 0;  // total, the window turns them into KB/s
  std::uint64_t rx_bytes = 0;
  double calc_ms = 0.0;  // MasterCore time since the last frame
  std::vector<render::ReplicaLight> replicas;
};

struct MasterFrameResult {
  GuiEffects effects;                                 // tools, commands and quit for the master
  std::optional<protocol::JoystickButtons> joystick;  // the adopted joystick (nullopt: markers)
  bool closed = false;                                // the window was closed
};

struct MasterWindowStats {
  std::uint64_t frames = 0;
  double total_frame_ms = 0.0;
  std::uint64_t clicks = 0;  // audio cues asked for (also without a device)
  std::uint64_t chimes = 0;
  std::uint64_t screenshots = 0;
  std::uint64_t thumbnails = 0;
};

// A line for the program's log (this layer has no logger).
struct LogLine {
  bool warning = false;
  std::string text;
};

class MasterWindow {
 public:
  static std::unique_ptr<MasterWindow> create(const config::Config& config,
                                              const MasterWindowOptions& options,
                                              std::string* error);
  ~MasterWindow();
  MasterWindow(const MasterWindow&) = delete;
  MasterWindow& operator=(const MasterWindow&) = delete;

  // True when GLFW saw a joystick at start (the master then waits for a button press).
  bool joystick_present() const;
  void frame(const MasterFrame& in, MasterFrameResult& out);
  // The last frame, with the final screenshots; "" or the first error.
  std::string finish(const MasterFrame& in);
  // After a save: the tool's chime, and the thumbnail PNG next to the PLY
  // (render/mesh_thumbnail).
  void saved(const std::string& path, const replica::Scene& scene);
  const MasterWindowStats& stats() const { return stats_; }
  const std::string& audio_status() const;
  // What happened since the last call (window, joystick, screenshots, thumbnails).
  [[nodiscard]] std::vector<LogLine> take_log();

  struct Impl;  // opaque (public for the GLFW key callback)

 private:
  explicit MasterWindow(std::unique_ptr<Impl> impl);
  void draw_scene(const MasterFrame& in);
  std::vector<render::GuiCommand> draw_gui(const MasterFrame& in);
  void cues(const MasterFrame& in);
  std::unique_ptr<Impl> impl_;
  MasterWindowStats stats_;
};

}  // namespace imc::master::gui
