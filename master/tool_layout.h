// The tool models on the shelves at the sides of the room (thesis §2.3.3, Figure 2.11):
// editing tools on the left wall, modelling tools on the right, saved meshes and the
// colour palette beside them, each at a fixed position in room coordinates. A tool is
// picked by proximity of the joystick, with gaps between tools so the pick is
// unambiguous. Constant data and pure functions; not replicated (ids travel in commands).
#pragma once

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
  pipes = 6,        // the "snake" modeller
  landscape = 7,
  blob_cube = 8,
  blob_sphere = 9,
  blob_cylinder = 10,
  blob_cone = 11,
  blob_pyramid = 12,
  reset = 13,
  color_0 = 14,     // palette: color_0 .. color_5
  load_0 = 20,      // the five most recent saves: load_0 .. load_4
  count = 25,
};

struct ToolModel {
  ToolId id;
  std::string_view name;
  DVec3 position;              // centre of the model, metres, room frame
  protocol::Rgba color{};      // palette tools: the colour they select
};

// All tools, in ToolId order.
[[nodiscard]] std::span<const ToolModel> tool_layout();
[[nodiscard]] const ToolModel& tool(ToolId id);

// The pick radius around a tool's centre (gaps between tools are larger than 2x it).
inline constexpr double kToolPickRadiusM = 0.12;

// The tool whose centre is nearest to `point` within kToolPickRadiusM, if any
// (ties go to the lower id).
[[nodiscard]] std::optional<ToolId> tool_near(const DVec3& point);

}  // namespace imc::master
