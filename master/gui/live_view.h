// What a live program (imc-replica's window, imc-master's user view) draws each frame
// from the replicated Scene and the view-only poses, following docs/render.md "How the
// programs use it": the mesh buffers kept current from the mesh's change journal
// (MeshSurface::sync), the cursor radius, dragging and flags from the Scene
// (SceneReader), the tool shelf from master/tool_layout with the Scene's selected and
// highlighted tool, the info screen, and the [render] switches of the config.
// Reads the Scene, never changes it. One per GL context, used from its thread.
// Not on the replicated path.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "config/config.h"
#include "protocol/sync_buffer.h"
#include "render/image.h"
#include "render/mesh_surface.h"
#include "render/scene_view.h"
#include "render/surface_buffers.h"
#include "render/view_renderer.h"
#include "replica/scene.h"

namespace imc::master::gui {

// The config's [render] switches (thesis §3.3.2).
render::RenderOptions render_options(const config::Config& config);

// master/tool_layout as shelf models: side from x, slot from z, tier from y, palette
// colours, with the selected tool marked.
render::ToolShelfState shelf_tools(std::optional<std::uint32_t> selected);

// The poses of one sync buffer: head between the eyes with the glasses' rotation, the
// wand at the joystick, the cursor at the display position (visible).
render::ViewState view_from_sync(const protocol::SyncBuffer& sync);

// The bound window's back buffer (framebuffer 0), top row first: read after draw and
// before swap_buffers for a screenshot of what the window shows.
render::Image read_window_pixels(int width, int height);

struct DrawStats {
  render::SyncStats mesh;   // the last MeshSurface::sync
  bool tools_changed = false;
};

class SceneDrawer {
 public:
  struct Created {
    std::unique_ptr<SceneDrawer> drawer;
    std::string error;
  };
  // Needs the GL context current.
  static Created create(const config::Config& config);

  // The frame for this Scene and these poses (view_projection and eye still to set):
  // syncs the mesh buffers, reads the Scene's view values, updates tools and the info
  // screen when they changed. `now_ms`: the program's clock (info screen fade only).
  render::FrameInput prepare(const replica::Scene& scene, const render::ViewState& view, std::uint64_t now_ms);
  render::ViewRenderer& renderer() { return *renderer_; }
  const DrawStats& stats() const { return stats_; }
  render::RenderOptions& options() { return options_; }

 private:
  SceneDrawer() = default;
  std::unique_ptr<render::ViewRenderer> renderer_;
  std::unique_ptr<render::SurfaceBuffers> buffers_;
  render::MeshSurface surface_;
  render::SceneReader reader_;
  render::RenderOptions options_;
  std::optional<std::optional<std::uint32_t>> shown_tool_;  // outer empty: never set
  std::string shown_info_;
  DrawStats stats_;
};

}  // namespace imc::master::gui
