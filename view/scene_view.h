// Reads what a view needs from the replicated Scene (read-only): the cursor radius and
// whether a drag is running, debug mesh, material blending for landscapes (their
// vertex RGBA are sand/grass/rock/snow weights), the selected/highlighted tool ids and
// the info screen with its fade and decoded image. Keeps the fade clock and the
// decoded image between frames; one per view, single-threaded. Not replicated.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "render/info_message.h"
#include "render/view_renderer.h"
#include "render/view_state.h"
#include "replica/scene.h"

namespace imc::view {

struct SceneView {
  float cursor_radius_m = 0.0f;
  bool dragging = false;
  bool debug_mesh = false;
  bool multi_texture = false;
  std::optional<std::uint32_t> selected_tool;  // room/tool_shelf ids
  std::optional<std::uint32_t> highlighted_tool;
  render::InfoScreenState info;
};

class SceneReader {
 public:
  // `now_ms`: the program's clock, for the info screen fade only.
  SceneView read(const replica::Scene& scene, std::uint64_t now_ms);
  // Copies the cursor radius/dragging and the options into a frame (position and
  // visibility of the cursor come from the sync buffer, not from here).
  static void apply(const SceneView& view, render::FrameInput& frame);
  // The decoding error of the current info image, if any.
  const std::optional<base::Error>& image_error() const { return image_error_; }

 private:
  render::InfoFade fade_;
  std::uint32_t image_id_ = 0;
  std::size_t image_bytes_ = 0;
  render::InfoImage image_;
  std::optional<base::Error> image_error_;
};

}  // namespace imc::view
