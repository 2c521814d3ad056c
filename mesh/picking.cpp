// Spotlight / nearest-vertex ratings, their grid and brute-force searches, and ray
// casting (see picking.h).
#include "mesh/picking.h"

#include <algorithm>

#include "mesh/det_math.h"

namespace imc::mesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double length(glm::dvec3 v) { return det::sqrt(glm::dot(v, v)); }

// Distance from o to the box [lo, hi] (0 inside).
double box_distance(glm::dvec3 o, glm::dvec3 lo, glm::dvec3 hi) {
  const glm::dvec3 d = glm::max(glm::max(lo - o, o - hi), glm::dvec3(0.0));
  return length(d);
}

bool finite(double x) { return x - x == 0.0; }

}  // namespace

SpotlightRating::SpotlightRating(const Spotlight& s)
    : o_(s.origin),
      dir_(0.0),
      has_dir_(false),
      max_(s.max_distance >= 0.0f ? s.max_distance : 0.0f),
      slope_(0.0),
      near_(s.near_radius >= 0.0f ? s.near_radius : 0.0f),
      weight_(s.ray_weight >= 0.0f ? s.ray_weight : 0.0f) {
  const glm::dvec3 d(s.direction);
  const double len = length(d);
  if (len > 0.0 && finite(len)) {
    dir_ = d / len;
    has_dir_ = true;
  }
  double angle = s.cone_half_angle_deg;
  angle = angle < 0.0 ? 0.0 : angle > 89.0 ? 89.0 : angle;
  const auto sc = det::sincos(angle * (det::kPi / 180.0));
  slope_ = sc.sin / sc.cos;
}

double SpotlightRating::ray_distance(glm::dvec3 d, double& t) const {
  t = has_dir_ ? glm::dot(d, dir_) : 0.0;
  if (t <= 0.0) {
    t = 0.0;
    return length(d);
  }
  return length(d - t * dir_);
}

double SpotlightRating::operator()(glm::vec3 p) const {
  const glm::dvec3 d = glm::dvec3(p) - o_;
  const double dist = length(d);
  if (!(dist <= max_)) return kInf;
  double t = 0.0;
  const double r = ray_distance(d, t);
  if (r > near_ + slope_ * t) return kInf;
  return dist + weight_ * r;
}

double SpotlightRating::box_bound(glm::dvec3 lo, glm::dvec3 hi) const {
  const double dist = box_distance(o_, lo, hi);
  if (dist > max_) return kInf;
  // distance_to_ray is 1-Lipschitz, t is too: bound both from the box centre.
  const glm::dvec3 c = (lo + hi) * 0.5;
  const double half_diag = 0.5 * length(hi - lo);
  double t = 0.0;
  const double rc = ray_distance(c - o_, t);
  const double r_lo = std::max(rc - half_diag, 0.0);
  if (r_lo > near_ + slope_ * (t + half_diag)) return kInf;
  return dist + weight_ * r_lo;
}

VertexPick pick_spotlight(const SpatialGrid& grid, const Spotlight& spotlight) {
  const SpotlightRating rate(spotlight);
  const SpatialGrid::Best b =
      grid.search(rate, [&](glm::dvec3 lo, glm::dvec3 hi) { return rate.box_bound(lo, hi); });
  return {b.vertex, b.rating};
}

VertexPick nearest_vertex(const SpatialGrid& grid, glm::vec3 p, float max_distance) {
  const glm::dvec3 o(p);
  const double max = max_distance;
  const SpatialGrid::Best b = grid.search(
      [&](glm::vec3 q) {
        const double d = length(glm::dvec3(q) - o);
        return d <= max ? d : kInf;
      },
      [&](glm::dvec3 lo, glm::dvec3 hi) {
        const double d = box_distance(o, lo, hi);
        return d <= max ? d : kInf;
      },
      o, 1.0);
  return {b.vertex, b.rating};
}

namespace {
template <class Rate>
VertexPick brute(const Mesh& mesh, Rate&& rate) {
  VertexPick best;
  for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i) {
    if (mesh.is_deleted(VertexId(i))) continue;
    const double r = rate(mesh.position(VertexId(i)));
    if (r < best.rating) best = {VertexId(i), r};  // ascending ids: first wins ties
  }
  return best;
}
}  // namespace

VertexPick pick_spotlight_brute(const Mesh& mesh, const Spotlight& spotlight) {
  return brute(mesh, SpotlightRating(spotlight));
}

VertexPick nearest_vertex_brute(const Mesh& mesh, glm::vec3 p, float max_distance) {
  const glm::dvec3 o(p);
  const double max = max_distance;
  return brute(mesh, [&](glm::vec3 q) {
    const double d = length(glm::dvec3(q) - o);
    return d <= max ? d : kInf;
  });
}

bool intersect_triangle(glm::dvec3 o, glm::dvec3 dir, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, double& t,
                        double& u, double& v) {
  const glm::dvec3 e1 = b - a;
  const glm::dvec3 e2 = c - a;
  const glm::dvec3 p = glm::cross(dir, e2);
  const double det = glm::dot(e1, p);
  if (det == 0.0 || !finite(det)) return false;  // parallel or degenerate
  const double inv = 1.0 / det;
  const glm::dvec3 s = o - a;
  const double uu = glm::dot(s, p) * inv;
  if (uu < 0.0 || uu > 1.0) return false;
  const glm::dvec3 q = glm::cross(s, e1);
  const double vv = glm::dot(dir, q) * inv;
  if (vv < 0.0 || uu + vv > 1.0) return false;
  const double tt = glm::dot(e2, q) * inv;
  if (tt < 0.0) return false;
  t = tt;
  u = uu;
  v = vv;
  return true;
}

RayHit raycast(const Mesh& mesh, glm::vec3 origin, glm::vec3 direction, double max_t) {
  RayHit hit;
  const glm::dvec3 o(origin);
  const glm::dvec3 d(direction);
  for (std::uint32_t f = 0; f < mesh.face_slots(); ++f) {
    const FaceId face(f);
    if (mesh.is_deleted(face)) continue;
    const auto v = mesh.face_vertices(face);
    double t = 0.0, u = 0.0, w = 0.0;
    if (!intersect_triangle(o, d, glm::dvec3(mesh.position(v[0])), glm::dvec3(mesh.position(v[1])),
                            glm::dvec3(mesh.position(v[2])), t, u, w)) {
      continue;
    }
    if (t <= max_t && t < hit.t) {
      hit.face = face;
      hit.t = t;
      hit.u = u;
      hit.v = w;
    }
  }
  if (hit.face.is_valid()) hit.position = surface_point(mesh, hit.face, hit.u, hit.v);
  return hit;
}

glm::vec3 surface_point(const Mesh& mesh, FaceId f, double u, double v) {
  const auto c = mesh.face_vertices(f);
  const glm::dvec3 a(mesh.position(c[0]));
  const glm::dvec3 b(mesh.position(c[1]));
  const glm::dvec3 e(mesh.position(c[2]));
  return glm::vec3(a + u * (b - a) + v * (e - a));
}

glm::vec4 surface_color(const Mesh& mesh, FaceId f, double u, double v) {
  const auto c = mesh.face_vertices(f);
  const glm::dvec4 a(mesh.color(c[0]));
  const glm::dvec4 b(mesh.color(c[1]));
  const glm::dvec4 e(mesh.color(c[2]));
  return glm::vec4((1.0 - u - v) * a + u * b + v * e);
}

}  // namespace imc::mesh
