// Picking a shelf tool by proximity (see tool_selection.h).
#include "master/tool_selection.h"

#include "base/det_math.h"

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

std::optional<PointedTool> tool_pointed_at(const DVec3& origin, const DVec3& direction) {
  const double len2 =
      direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2];
  if (!(len2 > 0.0)) return std::nullopt;
  const double len = base::det::sqrt(len2);
  const DVec3 d{direction[0] / len, direction[1] / len, direction[2] / len};
  std::optional<PointedTool> best;
  const double r2 = kToolPointRadiusM * kToolPointRadiusM;
  for (const room::ShelfTool& t : room::tool_shelf()) {
    const DVec3 oc{t.position[0] - origin[0], t.position[1] - origin[1], t.position[2] - origin[2]};
    const double along = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
    const double c2 = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2];
    double dist = 0.0;
    if (c2 > r2) {  // outside: the nearer crossing, ahead of the origin
      const double h2 = r2 - (c2 - along * along);
      if (along <= 0.0 || h2 < 0.0) continue;
      dist = along - base::det::sqrt(h2);
    }
    if (dist > kToolPointRangeM) continue;
    if (!best || dist < best->distance_m) best = PointedTool{t.id, dist};  // ids ascend
  }
  return best;
}

}  // namespace imc::master
