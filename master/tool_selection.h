// Tool selection (thesis §2.3.3, §5.1): a tool model on the shelves (room/tool_shelf.h)
// is picked by the proximity of the joystick (touch), with gaps between the models
// wider than twice the pick radius so the pick is unambiguous, or by the wand's ray
// (look-and-point): the first model the ray meets. Pure functions of constant data;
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

// Look-and-point: each model is a sphere of kToolPointRadiusM around its centre (it
// holds the 0.16 m model's visible body; the spheres of neighbours, 0.45 m apart, do
// not overlap). The ray origin + t * direction (direction need not be unit; t >= 0,
// |t * direction| <= kToolPointRangeM) meets it where the sphere's surface is first
// crossed, or at t = 0 when the origin is inside. The model met first wins; an exact
// tie goes to the lower id; a zero direction or no model met: nullopt.
inline constexpr double kToolPointRadiusM = 0.12;
inline constexpr double kToolPointRangeM = 4.0;
struct PointedTool {
  room::ToolId id;
  double distance_m = 0.0;  // from the origin to where the ray meets the sphere
};
[[nodiscard]] std::optional<PointedTool> tool_pointed_at(const DVec3& origin,
                                                         const DVec3& direction);

}  // namespace imc::master
