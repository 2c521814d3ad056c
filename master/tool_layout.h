// The tool models on the shelves at the sides of the room (thesis §2.3.3, Figure 2.11):
// editing tools on the left shelf (x = -1.35 m), modelling tools on the right (x =
// +1.35 m), slots 0.45 m apart from z = -1.05 m on the tier at y = 1.07 m (where
// render/environment puts them), palette, reset, pyramid and the five saved meshes on
// a second tier at y = 1.45 m. Each has a fixed position in room coordinates. A tool is
// picked by proximity of the joystick, with gaps between tools so the pick is
// unambiguous. Constant data and pure functions; not replicated (ids travel in commands).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "master/input_frame.h"
#include "protocol/command.h"

namespace imc::master {

enum class ToolId : std::uint32_t {
  cursor_bigger = 0,
  sculpt_mode = 1,
  paint_mode = 2,
  save = 3,
  cursor_smaller = 4,
  drag_mode = 5,
  pipes = 6,  // the "snake" modeller
  landscape = 7,
  blob_cube = 8,
  blob_sphere = 9,
  blob_cylinder = 10,
  blob_cone = 11,
  blob_pyramid = 12,
  reset = 13,
  color_0 = 14,  // palette: color_0 .. color_4 (sand, grass, rock, snow, red)
  load_0 = 19,   // the five most recent saves: load_0 .. load_4
  count = 24,
};

struct ToolModel {
  ToolId id;
  std::string_view name;
  DVec3 position;          // centre of the model, metres, room frame
  protocol::Rgba color{};  // palette tools: the colour they select
};

// All tools, in ToolId order.
[[nodiscard]] std::span<const ToolModel> tool_layout();
[[nodiscard]] const ToolModel& tool(ToolId id);

// The pick radius around a tool's centre (gaps between tools are larger than 2x it).
inline constexpr double kToolPickRadiusM = 0.15;
inline constexpr std::size_t kPaletteSize = 5;
inline constexpr std::size_t kLoadSlots = 5;

// The tool whose centre is nearest to `point` within kToolPickRadiusM, if any
// (ties go to the lower id).
[[nodiscard]] std::optional<ToolId> tool_near(const DVec3& point);

}  // namespace imc::master
