// The fixed tool layout of the room (see tool_layout.h).
#include "master/tool_layout.h"

#include <array>

namespace imc::master {
namespace {

constexpr double kShelfX = 1.35;
constexpr double kTier1Y = 1.07;  // render/environment: shelf top 0.95 + 0.75 * tool size 0.16
constexpr double kTier2Y = 1.45;
constexpr double kSlot0Z = -1.05;
constexpr double kSlotSpacing = 0.45;

constexpr DVec3 left(int slot, double y) {
  return {-kShelfX, y, kSlot0Z + slot * kSlotSpacing};
}
constexpr DVec3 right(int slot, double y) {
  return {kShelfX, y, kSlot0Z + slot * kSlotSpacing};
}

// Landscape colours are texture-blend weights (thesis §2.4.3): r sand, g grass, b rock, a snow.
const std::array<ToolModel, static_cast<std::size_t>(ToolId::count)> kTools = {{
    {ToolId::cursor_bigger, "increase cursor size", left(0, kTier1Y), {}},
    {ToolId::sculpt_mode, "sculpt mode", left(1, kTier1Y), {}},
    {ToolId::paint_mode, "paint mode", left(2, kTier1Y), {}},
    {ToolId::save, "save mesh", left(3, kTier1Y), {}},
    {ToolId::cursor_smaller, "decrease cursor size", left(4, kTier1Y), {}},
    {ToolId::drag_mode, "drag mode", left(5, kTier1Y), {}},
    {ToolId::pipes, "snake modeller", right(0, kTier1Y), {}},
    {ToolId::landscape, "landscape modeller", right(1, kTier1Y), {}},
    {ToolId::blob_cube, "blob modeller cube", right(2, kTier1Y), {}},
    {ToolId::blob_sphere, "blob modeller sphere", right(3, kTier1Y), {}},
    {ToolId::blob_cylinder, "blob modeller cylinder", right(4, kTier1Y), {}},
    {ToolId::blob_cone, "blob modeller cone", right(5, kTier1Y), {}},
    {ToolId::blob_pyramid, "blob modeller pyramid", right(5, kTier2Y), {}},
    {ToolId::reset, "reset", left(5, kTier2Y), {}},
    {static_cast<ToolId>(14), "colour sand", left(0, kTier2Y), {1.0f, 0.0f, 0.0f, 0.0f}},
    {static_cast<ToolId>(15), "colour grass", left(1, kTier2Y), {0.0f, 1.0f, 0.0f, 0.0f}},
    {static_cast<ToolId>(16), "colour rock", left(2, kTier2Y), {0.0f, 0.0f, 1.0f, 0.0f}},
    {static_cast<ToolId>(17), "colour snow", left(3, kTier2Y), {0.0f, 0.0f, 0.0f, 1.0f}},
    {static_cast<ToolId>(18), "colour red", left(4, kTier2Y), {0.9f, 0.1f, 0.1f, 1.0f}},
    {static_cast<ToolId>(19), "load saved mesh 1", right(0, kTier2Y), {}},
    {static_cast<ToolId>(20), "load saved mesh 2", right(1, kTier2Y), {}},
    {static_cast<ToolId>(21), "load saved mesh 3", right(2, kTier2Y), {}},
    {static_cast<ToolId>(22), "load saved mesh 4", right(3, kTier2Y), {}},
    {static_cast<ToolId>(23), "load saved mesh 5", right(4, kTier2Y), {}},
}};

}  // namespace

std::span<const ToolModel> tool_layout() {
  return kTools;
}

const ToolModel& tool(ToolId id) {
  return kTools[static_cast<std::size_t>(id)];
}

std::optional<ToolId> tool_near(const DVec3& point) {
  std::optional<ToolId> best;
  double best_d2 = kToolPickRadiusM * kToolPickRadiusM;
  for (const ToolModel& t : kTools) {
    const double dx = point[0] - t.position[0], dy = point[1] - t.position[1],
                 dz = point[2] - t.position[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 <= best_d2 && (!best || d2 < best_d2)) {
      best = t.id;
      best_d2 = d2;
    }
  }
  return best;
}

}  // namespace imc::master
