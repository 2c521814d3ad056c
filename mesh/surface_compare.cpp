// Sampled Hausdorff distance and colour difference of two surfaces (see surface_compare.h).
#include "mesh/surface_compare.h"

#include <algorithm>
#include <vector>

#include "base/det_math.h"
#include "mesh/surface_projector.h"

namespace imc::mesh {

namespace {

// A surface point and the RGB interpolated there.
struct Sample {
  glm::dvec3 p{0.0};
  glm::dvec3 rgb{0.0};
};

// Live faces in slot order: the order SurfaceProjector numbers its triangles in.
std::vector<FaceId> live_faces(const Mesh& m) {
  std::vector<FaceId> f;
  f.reserve(m.face_count());
  for (std::uint32_t i = 0; i < m.face_slots(); ++i)
    if (m.is_live(FaceId(i))) f.push_back(FaceId(i));
  return f;
}

glm::dvec3 rgb(const Mesh& m, VertexId v) {
  return glm::dvec3(glm::vec3(m.color(v)));
}

// Barycentric weights of q (on or near triangle a, b, c), clamped to the triangle.
glm::dvec3 barycentric(glm::dvec3 q, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const glm::dvec3 v0 = b - a, v1 = c - a, v2 = q - a;
  const double d00 = glm::dot(v0, v0), d01 = glm::dot(v0, v1), d11 = glm::dot(v1, v1);
  const double d20 = glm::dot(v2, v0), d21 = glm::dot(v2, v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(den > 0.0)) return {1.0, 0.0, 0.0};
  double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  v = std::clamp(v, 0.0, 1.0);
  w = std::clamp(w, 0.0, 1.0 - v);
  return {1.0 - v - w, v, w};
}

class Xorshift {
 public:
  explicit Xorshift(std::uint64_t seed) : s_(seed ? seed : 0x9E3779B97F4A7C15ull) {}
  double unit() {  // [0, 1) from the top 53 bits
    s_ ^= s_ << 13;
    s_ ^= s_ >> 7;
    s_ ^= s_ << 17;
    return static_cast<double>(s_ >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

std::vector<Sample> samples_of(const Mesh& m, std::uint32_t face_samples, std::uint64_t seed) {
  std::vector<Sample> out;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (m.is_live(v) && !m.is_isolated(v)) out.push_back({glm::dvec3(m.position(v)), rgb(m, v)});
  }
  const std::vector<FaceId> faces = live_faces(m);
  if (faces.empty()) return out;
  std::vector<double> cumulative;
  cumulative.reserve(faces.size());
  double total = 0.0;
  for (FaceId f : faces) {
    const auto v = m.face_vertices(f);
    const glm::dvec3 a(m.position(v[0])), b(m.position(v[1])), c(m.position(v[2]));
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    total += 0.5 * base::det::sqrt(glm::dot(cr, cr));
    cumulative.push_back(total);
  }
  Xorshift rng(seed);
  for (std::uint32_t k = 0; k < face_samples && total > 0.0; ++k) {
    const double pick = rng.unit() * total;
    const std::size_t at = static_cast<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    const auto v = m.face_vertices(faces[std::min(at, faces.size() - 1)]);
    double r1 = rng.unit(), r2 = rng.unit();
    if (r1 + r2 > 1.0) {  // fold the square onto the triangle: uniform by area
      r1 = 1.0 - r1;
      r2 = 1.0 - r2;
    }
    const double r0 = 1.0 - r1 - r2;
    out.push_back({glm::dvec3(m.position(v[0])) * r0 + glm::dvec3(m.position(v[1])) * r1 +
                       glm::dvec3(m.position(v[2])) * r2,
                   rgb(m, v[0]) * r0 + rgb(m, v[1]) * r1 + rgb(m, v[2]) * r2});
  }
  return out;
}

struct OneWay {
  double max = 0.0, sum = 0.0;
  double color_sum2 = 0.0, color_max = 0.0;
  std::size_t n = 0;
};

// Distances from the samples to `target` (and colour differences against it).
OneWay measure(const std::vector<Sample>& from, const Mesh& target) {
  const SurfaceProjector proj(target);
  const std::vector<FaceId> faces = live_faces(target);
  OneWay w;
  std::uint32_t hint = SurfaceProjector::kNoTriangle;
  for (const Sample& s : from) {
    const SurfaceProjector::Hit hit = proj.closest(s.p, hint);
    if (hit.triangle == SurfaceProjector::kNoTriangle) continue;
    hint = hit.triangle;
    const double d = base::det::sqrt(hit.dist2);
    w.max = std::max(w.max, d);
    w.sum += d;
    const auto t = proj.triangle(hit.triangle);
    const glm::dvec3 bc = barycentric(hit.point, t[0], t[1], t[2]);
    const auto v = target.face_vertices(faces[hit.triangle]);
    const glm::dvec3 c =
        rgb(target, v[0]) * bc.x + rgb(target, v[1]) * bc.y + rgb(target, v[2]) * bc.z;
    const glm::dvec3 diff = c - s.rgb;
    const double e2 = glm::dot(diff, diff);
    w.color_sum2 += e2;
    w.color_max = std::max(w.color_max, base::det::sqrt(e2));
    ++w.n;
  }
  return w;
}

}  // namespace

SurfaceComparison compare_surfaces(const Mesh& reference, const Mesh& other,
                                   std::uint32_t face_samples, std::uint64_t seed) {
  SurfaceComparison r;
  const std::vector<Sample> ref = samples_of(reference, face_samples, seed);
  const std::vector<Sample> oth = samples_of(other, face_samples, seed + 1);
  const OneWay forward = measure(ref, other);
  const OneWay back = measure(oth, reference);
  r.hausdorff = std::max(forward.max, back.max);
  const std::size_t n = forward.n + back.n;
  r.mean_distance = n ? (forward.sum + back.sum) / static_cast<double>(n) : 0.0;
  r.color_rms =
      forward.n ? base::det::sqrt(forward.color_sum2 / static_cast<double>(forward.n)) : 0.0;
  r.color_max = forward.color_max;
  r.samples = forward.n;
  glm::dvec3 lo(0.0), hi(0.0);
  bool first = true;
  for (const Sample& s : ref) {
    lo = first ? s.p : glm::min(lo, s.p);
    hi = first ? s.p : glm::max(hi, s.p);
    first = false;
  }
  const double diag = base::det::sqrt(glm::dot(hi - lo, hi - lo));
  r.hausdorff_of_diagonal = diag > 0.0 ? r.hausdorff / diag : 0.0;
  return r;
}

}  // namespace imc::mesh
