// Picking a shelf tool by proximity (see tool_selection.h).
#include "master/tool_selection.h"

namespace imc::master {

std::optional<room::ToolId> tool_near(const DVec3& point) {
  std::optional<room::ToolId> best;
  double best_d2 = kToolPickRadiusM * kToolPickRadiusM;
  for (const room::ShelfTool& t : room::tool_shelf()) {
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
