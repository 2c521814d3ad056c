// Closest points on a triangle surface through a uniform grid (see surface_projector.h).
#include "mesh/surface_projector.h"

#include <algorithm>
#include <cmath>

#include "base/det_math.h"

namespace imc::mesh {

glm::dvec3 closest_on_triangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = va + vb + vc;
  if (!(denom != 0.0)) return a;  // degenerate triangle: its vertices were handled above
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

SurfaceProjector::SurfaceProjector(const Mesh& mesh) {
  for (std::uint32_t i = 0; i < mesh.face_slots(); ++i) {
    if (!mesh.is_live(FaceId(i))) continue;
    const auto v = mesh.face_vertices(FaceId(i));
    tris_.push_back({glm::dvec3(mesh.position(v[0])), glm::dvec3(mesh.position(v[1])),
                     glm::dvec3(mesh.position(v[2]))});
  }
  if (tris_.empty()) return;
  glm::dvec3 hi = tris_[0].a;
  lo_ = tris_[0].a;
  double edges = 0.0;
  for (const Tri& t : tris_) {
    for (const glm::dvec3& x : {t.a, t.b, t.c}) {
      lo_ = glm::min(lo_, x);
      hi = glm::max(hi, x);
    }
    edges += base::det::sqrt(glm::dot(t.b - t.a, t.b - t.a)) +
             base::det::sqrt(glm::dot(t.c - t.b, t.c - t.b)) +
             base::det::sqrt(glm::dot(t.a - t.c, t.a - t.c));
  }
  // Cells about one mean edge long (a few triangles each), at most ~8 per triangle.
  const glm::dvec3 extent = hi - lo_;
  double cell = edges / (3.0 * static_cast<double>(tris_.size()));
  const double span = std::max(extent.x, std::max(extent.y, extent.z));
  if (!(cell > span * 1e-6)) cell = span > 0.0 ? span * 1e-6 : 1.0;
  const double max_cells = 8.0 * static_cast<double>(tris_.size()) + 64.0;
  for (;;) {
    const glm::dvec3 n = glm::floor(extent / cell) + 1.0;
    if (n.x * n.y * n.z <= max_cells) {
      dims_ = glm::ivec3(n);
      break;
    }
    cell *= 1.25;
  }
  inv_cell_ = 1.0 / cell;
  cell2_ = cell * cell;
  const std::size_t cells = static_cast<std::size_t>(dims_.x) * static_cast<std::size_t>(dims_.y) *
                            static_cast<std::size_t>(dims_.z);
  start_.assign(cells + 1, 0);
  auto for_cells = [&](const Tri& t, auto&& f) {
    const glm::ivec3 a = cell_of(glm::min(t.a, glm::min(t.b, t.c)));
    const glm::ivec3 b = cell_of(glm::max(t.a, glm::max(t.b, t.c)));
    for (int z = a.z; z <= b.z; ++z)
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) f(index({x, y, z}));
  };
  for (const Tri& t : tris_) for_cells(t, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < tris_.size(); ++i)
    for_cells(tris_[i], [&](std::size_t c) { items_[fill[c]++] = i; });
}

glm::ivec3 SurfaceProjector::cell_of(glm::dvec3 p) const {
  glm::ivec3 c;
  for (int k = 0; k < 3; ++k) {
    const double v = std::floor((p[k] - lo_[k]) * inv_cell_);
    c[k] = !(v > 0.0) ? 0 : v >= dims_[k] - 1 ? dims_[k] - 1 : static_cast<int>(v);  // NaN -> 0
  }
  return c;
}

void SurfaceProjector::rate(std::uint32_t t, glm::dvec3 p, Hit& best) const {
  const Tri& tri = tris_[t];
  const glm::dvec3 q = closest_on_triangle(p, tri.a, tri.b, tri.c);
  const glm::dvec3 d = q - p;
  const double d2 = glm::dot(d, d);
  if (d2 < best.dist2 || (d2 == best.dist2 && t < best.triangle)) best = {q, d2, t};
}

void SurfaceProjector::rate_cell(std::size_t cell, glm::dvec3 p, Hit& best) const {
  for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) rate(items_[k], p, best);
}

SurfaceProjector::Hit SurfaceProjector::closest(glm::dvec3 p, std::uint32_t hint) const {
  Hit best;
  if (tris_.empty()) return best;
  if (hint < tris_.size()) rate(hint, p, best);
  const glm::ivec3 c = cell_of(p);
  // A hint farther than a cell (a stale one, e.g. a reused vertex slot) would make the
  // ball below huge: then look for a nearer candidate around p's own cell as well.
  if (!(best.dist2 <= cell2_)) {
    // Shells of cells around p's cell until one holds a triangle.
    const int max_r = std::max(dims_.x, std::max(dims_.y, dims_.z));
    bool found = false;
    for (int r = 0; r <= max_r && !found; ++r) {
      const glm::ivec3 a = glm::max(c - r, glm::ivec3(0)), b = glm::min(c + r, dims_ - 1);
      for (int z = a.z; z <= b.z; ++z) {
        for (int y = a.y; y <= b.y; ++y) {
          for (int x = a.x; x <= b.x; ++x) {
            const glm::ivec3 o = glm::abs(glm::ivec3(x, y, z) - c);
            if (std::max(o.x, std::max(o.y, o.z)) != r) continue;
            const std::size_t cell = index({x, y, z});
            found = found || start_[cell] != start_[cell + 1];
            rate_cell(cell, p, best);
          }
        }
      }
    }
  }
  // Every triangle closer than the best candidate meets the ball through it, and is
  // listed in the cell of its nearest point: rate every cell the ball's box overlaps
  // (radius padded against rounding; cell_of is monotone, so the range is safe).
  const double rad = base::det::sqrt(best.dist2) * (1.0 + 1e-9) +
                     1e-12 * (std::abs(p.x) + std::abs(p.y) + std::abs(p.z));
  const glm::ivec3 a = cell_of(p - rad), b = cell_of(p + rad);
  for (int z = a.z; z <= b.z; ++z)
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x) rate_cell(index({x, y, z}), p, best);
  return best;
}

SurfaceDistance distance_to_surface(const Mesh& mesh, const SurfaceProjector& surface) {
  SurfaceDistance d;
  double sum = 0.0;
  for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!mesh.is_live(v) || mesh.is_isolated(v)) continue;
    const SurfaceProjector::Hit h = surface.closest(glm::dvec3(mesh.position(v)));
    if (h.triangle == SurfaceProjector::kNoTriangle) continue;
    const double dist = base::det::sqrt(h.dist2);
    d.max = std::max(d.max, dist);
    sum += dist;
    ++d.vertices;
  }
  d.mean = d.vertices == 0 ? 0.0 : sum / static_cast<double>(d.vertices);
  return d;
}

}  // namespace imc::mesh
