// What a live program (imc-replica's window, imc-master's user view) draws each frame
// from the replicated Scene and the view-only poses, following docs/render.md "How the
// programs use it": the mesh buffers kept current from the mesh's change journal
// (MeshSurface::sync), the cursor radius, dragging and flags from the Scene
// (SceneReader), the tool shelf from room/tool_shelf with the Scene's selected and
// highlighted tool, the info screen, and the [render] switches of the config.
// Reads the Scene, never changes it. One per GL context, used from its thread.
// Not on the replicated path.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "base/error.h"
#include "config/config.h"
#include "protocol/sync_buffer.h"
#include "render/image.h"
#include "render/mesh_surface.h"
#include "render/surface_buffers.h"
#include "render/view_renderer.h"
#include "replica/scene.h"
#include "view/scene_view.h"

namespace imc::view {

// The config's [render] switches (thesis §3.3.2).
render::RenderOptions render_options(const config::Config& config);

// The room's shelf table (room/tool_shelf.h) as shelf models: side, slot and tier, palette
// tools in the RGB colour they paint, the colour steps in their tint, the selected and the
// highlighted (pointed-at) tool marked. Used by every program that draws the room (imc-replica,
// imc-master, imc-replay render).
render::ToolShelfState shelf_tools(std::optional<std::uint32_t> selected,
                                   std::optional<std::uint32_t> highlighted = std::nullopt);

// The poses of one sync buffer: head between the eyes with the glasses' rotation, the
// wand at the joystick, the cursor at the display position (visible).
render::ViewState view_from_sync(const protocol::SyncBuffer& sync);

// The bound window's back buffer (framebuffer 0), top row first: read after draw and
// before swap_buffers for a screenshot of what the window shows.
render::Image read_window_pixels(int width, int height);

struct DrawStats {
  render::SyncStats mesh;  // the last MeshSurface::sync
  bool tools_changed = false;
  // Why the info screen's INFO TEXTURE image could not be decoded (nothing is drawn for
  // it); empty when it decoded or there is none.
  std::string info_image_error;
};

// The model matrix of an object's transform (scene mode): translate * rotate * scale.
glm::mat4 object_model(const protocol::Transform& t);

class SceneDrawer {
 public:
  // Needs the GL context current. Errors: ViewRenderer::create's.
  static base::Result<std::unique_ptr<SceneDrawer>> create(const config::Config& config);

  // The frame for this Scene and these poses (view_projection and eye still to set):
  // syncs the mesh buffers, reads the Scene's view values, updates tools and the info
  // screen when they changed. `now_ms`: the program's clock (info screen fade only).
  render::FrameInput prepare(const replica::Scene& scene, const render::ViewState& view,
                             std::uint64_t now_ms);
  // The gallery of saved meshes (Scene::state().gallery, MESH_SAVED). No mesh bytes
  // travel: each program renders the thumbnail of its own mesh, identical on every
  // instance at that command. on_applied: after each command the program applied,
  // before the next one can change the mesh (imc-replica's hook); when the command was
  // a MESH_SAVED it renders the thumbnail (cheap otherwise). thumbnail_newest_save:
  // the same for the Scene's newest save when the caller knows the mesh has not changed
  // since (imc-master right after the save). Both need the drawer's GL context current
  // and leave a framebuffer of their own bound. A save this program never saw applied
  // (a late join, a restore past it) shows a blank picture in its frame.
  void on_applied(const replica::Scene& scene);
  void thumbnail_newest_save(const replica::Scene& scene);
  // The thumbnails rendered so far, by the seq of their MESH_SAVED (tests, stats).
  const std::map<std::uint64_t, render::InfoImage>& thumbnails() const { return thumbnails_; }

  render::ViewRenderer& renderer() { return *renderer_; }
  const DrawStats& stats() const { return stats_; }
  render::RenderOptions& options() { return options_; }

 private:
  SceneDrawer() = default;
  std::unique_ptr<render::ViewRenderer> renderer_;
  std::unique_ptr<render::SurfaceBuffers> buffers_;
  render::MeshSurface surface_;
  // Scene mode: the GPU copies of the other objects, by id, refreshed when one's mesh
  // revision differs from the one uploaded (a parked mesh does not change; one that was
  // edited while active comes back with a new revision).
  struct ObjectSurface {
    render::MeshSurface surface;
    std::unique_ptr<render::SurfaceBuffers> buffers;
    std::uint64_t revision = ~std::uint64_t{0};
  };
  std::map<std::uint32_t, ObjectSurface> objects_;
  void prepare_objects(const replica::Scene& scene, render::FrameInput& f);
  view::SceneReader reader_;
  render::RenderOptions options_;
  // The shelf last given to the renderer: (selected, highlighted); empty: never set.
  std::optional<std::pair<std::optional<std::uint32_t>, std::optional<std::uint32_t>>> shown_tools_;
  std::string shown_info_;
  std::map<std::uint64_t, render::InfoImage> thumbnails_;  // by MESH_SAVED seq, pruned
  std::string shown_gallery_;  // the gallery last given to the renderer (seqs, pictures)
  DrawStats stats_;
};

}  // namespace imc::view
