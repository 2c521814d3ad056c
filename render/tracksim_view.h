// What the tracking simulator window shows (imc-tracksim --window): the room's walls
// as lines, a floor grid, the glasses and the joystick as markers at their poses, and
// the line from the glasses through the joystick (the cursor ray of thesis §2.3.4);
// seen from an overview camera or from the glasses. Builds FrameInputs for a
// ViewRenderer; owns its GPU batches (context current). Not on the replicated path.
#pragma once

#include <memory>
#include <vector>

#include "render/geometry.h"
#include "render/off_axis.h"
#include "render/view_renderer.h"
#include "render/view_state.h"

namespace imc::render {

struct TrackSimState {
  Pose glasses;
  Pose joystick;
  float trigger = 0.0f;  // 0..1: the joystick marker turns from blue to orange
};

// Marker colours, for tests and legends.
inline constexpr glm::vec4 kGlassesColor{0.1f, 0.9f, 0.9f, 1.0f};
inline constexpr glm::vec4 kJoystickColor{0.2f, 0.3f, 1.0f, 1.0f};

class TrackSimView {
 public:
  // `screens` give the walls drawn as outlines.
  explicit TrackSimView(const std::vector<ScreenGeometry>& screens);

  // The overview: from behind and above the room, looking at its centre.
  FrameInput overview(const TrackSimState& s, float aspect) const;
  // Through the glasses (a plain 70-degree camera along the head's -z).
  FrameInput glasses_view(const TrackSimState& s, float aspect) const;

 private:
  std::vector<Overlay> overlays(const TrackSimState& s) const;
  std::unique_ptr<GpuBatch> walls_, grid_, glasses_, joystick_, ray_;
};

}  // namespace imc::render
