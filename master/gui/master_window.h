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
#include "master/gui/test_hooks.h"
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
  std::string screenshot_dir = ".";    // where the screenshot hotkey / menu writes
  std::string final_screenshot;        // at exit: the last frame with the GUI (PNG)
  std::string final_scene_screenshot;  // at exit: the same frame without the GUI (PNG)
  // The end-to-end tests' scripted input (master/gui/test_hooks.h); empty in a session.
  TestInput test;
};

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

// "window: 120 frames, mean 16.70 ms; 3 clicks, 2 chimes (<audio>); 1 screenshots, 0
// thumbnails": the window's figures for the program's log at exit.
[[nodiscard]] std::string describe(const MasterWindowStats& stats, const std::string& audio_status);

// A line for the program's log (this layer has no logger).
struct LogLine {
  bool warning = false;
  std::string text;
};

class MasterWindow {
 public:
  // The window, or why none opened ("master window: <the GL context's reason>").
  [[nodiscard]] static base::Result<std::unique_ptr<MasterWindow>> create(
      const config::Config& config, const MasterWindowOptions& options);
  ~MasterWindow();
  MasterWindow(const MasterWindow&) = delete;
  MasterWindow& operator=(const MasterWindow&) = delete;

  // True when GLFW saw a joystick at start (the master then waits for a button press).
  bool joystick_present() const;
  void frame(const MasterFrame& in, MasterFrameResult& out);
  // The last frame, with the final screenshots; the first screenshot's error, if any.
  [[nodiscard]] base::Status finish(const MasterFrame& in);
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
