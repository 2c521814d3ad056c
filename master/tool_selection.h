// Tool selection (thesis §2.3.3): a tool model on the shelves (room/tool_shelf.h) is
// picked by the proximity of the joystick, with gaps between the models wider than
// twice the pick radius so the pick is unambiguous. Pure functions of constant data;
// not replicated (the ids travel in commands).
#pragma once

#include <optional>

#include "master/input_frame.h"
#include "room/tool_shelf.h"

namespace imc::master {

// The pick radius around a tool's centre (gaps between tools are larger than 2x it).
inline constexpr double kToolPickRadiusM = 0.15;

// The tool whose centre is nearest to `point` within kToolPickRadiusM, if any
// (ties go to the lower id).
[[nodiscard]] std::optional<room::ToolId> tool_near(const DVec3& point);

}  // namespace imc::master
