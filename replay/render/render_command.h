// imc-replay render: headless screenshots of a capture's scene (docs/render.md, "How
// the programs use it"). The capture is replayed through the same in-process master
// (MasterReplay) that verify / run use, to its final Scene or to the Scene as of one
// command sequence number; the head, joystick and cursor come from the input frame of
// the last event replayed, as the master's sync buffer would carry them. Then
// render/screenshots draws the named views offscreen and writes PNGs.
// Built only with render/ (imc_view; replay/render/CMakeLists.txt).
// Single-threaded (one GL context); not on the replicated path.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "config/config.h"
#include "master/input_frame.h"
#include "master/master_core.h"
#include "protocol/command.h"
#include "record/capture.h"
#include "render/offscreen.h"
#include "render/view_renderer.h"
#include "render/view_state.h"
#include "replica/scene.h"

namespace imc::replay::render {

struct RenderCommandOptions {
  std::string capture_path;
  std::vector<std::string> views;  // "SCREEN:EYE"; empty with `all`
  bool all = false;                // every configured replica view
  std::string out_path;            // with one view: the PNG
  std::string out_dir;             // with --all (or several views): DIR/front_left.png ...
  int width = 0;                   // 0: the screen's pixels times `scale`
  int height = 0;
  float scale = 1.0f;
  std::optional<std::uint64_t> at_seq;  // render the Scene as of this command
  std::string config_path;              // empty: the room configuration stored in the capture
};
// The whole command: checks, replay, drawing, PNGs; logs and returns the exit status
// (0, 2 for a usage or I/O error, 3 when a damaged capture's intact part was drawn).
int render(const RenderCommandOptions& o);

// The command line's own checks, before anything is read: one of --view / --all with
// --out / --out-dir, and an output place that can be written ("render: --view needs
// --out FILE.png", "/x/a.png: cannot write: no directory '/x'"); creates --out-dir.
[[nodiscard]] base::Status check_render_options(const RenderCommandOptions& o);
// Every --view names a view of the room and the size fits every screen ("render: view
// 'front:up': eye must be 'left' or 'right', got 'up'").
[[nodiscard]] base::Status check_views(const config::Config& config, const RenderCommandOptions& o);

// A capture replayed to the scene a screenshot shows. Holds the Scene by value.
struct ReplayedScene {
  config::Config config;
  replica::Scene scene;
  master::InputFrame input;              // the last input frame (glasses, joystick poses)
  protocol::Vec3 cursor{};               // the master's cursor (sync buffer display position)
  std::uint64_t time_ms = 0;             // capture time of the last event replayed
  std::uint64_t message_shown_ms = 0;    // capture time the current info message appeared
  std::uint64_t events = 0;              // events replayed
  std::vector<master::SavedMesh> saves;  // the meshes saved so far, newest first (the gallery)
  bool damaged = false;                  // the capture was cut short; its intact part was replayed
};

// Reads and replays `capture` (to `at_seq` when given; an error when the capture ends
// before it). `config_path` empty: the capture's own room configuration.
// Errors name the file ("FILE: --at 900: the capture's last command is seq 412").
[[nodiscard]] base::Result<std::unique_ptr<ReplayedScene>> replay_capture_file(
    const std::string& capture_path, const std::string& config_path,
    std::optional<std::uint64_t> at_seq);

// The two halves of replay_capture_file: the file and its room configuration (cheap,
// so a bad view name is reported before the replay), then the replay.
struct LoadedCapture {
  record::Capture capture;
  config::Config config;
  bool damaged = false;  // cut short: the intact part is kept (logged)
};
[[nodiscard]] base::Result<LoadedCapture> load_capture_for_render(const std::string& capture_path,
                                                                  const std::string& config_path);
// The error names what failed ("--at 900: ..."), not the file.
[[nodiscard]] base::Result<std::unique_ptr<ReplayedScene>> replay_capture(
    const record::Capture& capture, const config::Config& config,
    std::optional<std::uint64_t> at_seq);

// The frame a replica would draw of `r`: head / wand / cursor poses, the Scene's
// cursor radius, dragging and options (view::SceneReader::apply), and the tool shelf
// (room::tool_shelf with the Scene's selected / highlighted tool), the info screen.
// The mesh pointer is left null (the caller owns the GPU buffers).
struct SceneFrame {
  imc::render::FrameInput frame;
  imc::render::ToolShelfState tools;
  imc::render::InfoScreenState info;
};
SceneFrame scene_frame(const ReplayedScene& r);

// Scene mode: the active object's model matrix and the other objects into `frame`, each
// with its transform (as view::SceneDrawer draws them); their GPU buffers are appended
// to `buffers`, which must outlive the drawing. Needs a current GL context.
void add_scene_objects(const ReplayedScene& r, imc::render::FrameInput& frame,
                       std::vector<std::unique_ptr<imc::render::SurfaceBuffers>>& buffers);

// The gallery of the saved meshes: each PLY imported and drawn as a thumbnail (as
// imc-master writes them next to its saves). A save that cannot be read is left out,
// with a line in `warnings`. Needs the Offscreen's context.
imc::render::GalleryState gallery_of(imc::render::Offscreen& offscreen,
                                     const std::vector<master::SavedMesh>& saves,
                                     std::vector<std::string>& warnings, int size = 128);

}  // namespace imc::replay::render
