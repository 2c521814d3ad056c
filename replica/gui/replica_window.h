// The replica's window (docs/render.md "How the programs use it"): its screen and eye
// from the config, an undecorated window placed as `scripts/launch full` lays them out
// (render/view_layout full_layout), and each frame the Scene (mesh buffers from the
// change journal, cursor radius, tools, info screen) with the newest sync buffer's head,
// wand and cursor, drawn with the off-axis projection of its eye, then swapped.
// Reads the Scene only. Built with render/ (imc_view); one thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/error.h"
#include "config/config.h"
#include "protocol/sync_buffer.h"
#include "replica/scene.h"

namespace imc::replica::gui {

struct ReplicaWindowOptions {
  std::string screen = "front";
  config::Eye eye = config::Eye::left;
  float scale = 0.25f;       // window pixels = scale x the screen's pixels
  bool eight_views = false;  // place as in the eight-window layout (right eyes beside the left)
  std::string screenshot;    // write the last frame here (PNG) when the window closes
};

struct ReplicaWindowStats {
  std::uint64_t frames = 0;
  double total_frame_ms = 0.0;  // prepare + draw + swap, summed (the final frame not counted)
  double max_frame_ms = 0.0;
  std::uint64_t mesh_rebuilds = 0;
  std::uint64_t faces_changed = 0;
};
// "120 frames, mean 4.25 ms, max 31.00 ms per frame; 3 mesh rebuilds, 96 faces changed".
[[nodiscard]] std::string describe(const ReplicaWindowStats& stats);

class ReplicaWindow {
 public:
  // Opens the window; errors name the view ("view 'front:left': ...") or the GL
  // failure ("window front:left: GLFW: ...").
  static base::Result<std::unique_ptr<ReplicaWindow>> create(const config::Config& config,
                                                             const ReplicaWindowOptions& options);
  ~ReplicaWindow();
  ReplicaWindow(const ReplicaWindow&) = delete;
  ReplicaWindow& operator=(const ReplicaWindow&) = delete;

  // After each applied command (ReplicaLinkOptions::on_applied): a MESH_SAVED's
  // thumbnail of this replica's own mesh for the gallery (SceneDrawer::on_applied).
  void applied(const Scene& scene);
  // One frame; false once the user closed the window.
  bool frame(const Scene& scene, const protocol::SyncBuffer* sync);
  // The final frame: drawn, written to options.screenshot when set (the error names
  // the file).
  base::Status finish(const Scene& scene, const protocol::SyncBuffer* sync);
  // The link's frame hook (ReplicaLinkOptions::on_frame): frame(), or with `last`
  // finish(), its status kept in final_status(); false once the session should stop.
  bool show(const Scene& scene, const protocol::SyncBuffer* sync, bool last);
  const base::Status& final_status() const { return final_status_; }
  const ReplicaWindowStats& stats() const { return stats_; }

 private:
  struct Impl;
  explicit ReplicaWindow(std::unique_ptr<Impl> impl);
  void draw(const Scene& scene, const protocol::SyncBuffer* sync);
  std::unique_ptr<Impl> impl_;
  ReplicaWindowStats stats_;
  base::Status final_status_ = base::Ok{};
};

}  // namespace imc::replica::gui
