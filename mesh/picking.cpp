// Spotlight / nearest-vertex ratings, their grid and brute-force searches, and ray
// casting (see picking.h).
#include "mesh/picking.h"

#include <algorithm>
#include <cmath>

#include "base/det_math.h"

namespace imc::mesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double length(glm::dvec3 v) {
  return base::det::sqrt(glm::dot(v, v));
}

// Distance from o to the box [lo, hi] (0 inside).
double box_distance(glm::dvec3 o, glm::dvec3 lo, glm::dvec3 hi) {
  const glm::dvec3 d = glm::max(glm::max(lo - o, o - hi), glm::dvec3(0.0));
  return length(d);
}

bool finite(double x) {
  return x - x == 0.0;
}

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
  const auto sc = base::det::sincos(angle * (base::det::kPi / 180.0));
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
  const glm::dvec3 c = (lo + hi) * 0.5;
  const glm::dvec3 h = (hi - lo) * 0.5;  // half extents
  const glm::dvec3 d = c - o_;
  // Support of the box in direction u: max over the box of u . (p - c).
  auto support = [&](glm::dvec3 u) {
    return std::abs(u.x) * h.x + std::abs(u.y) * h.y + std::abs(u.z) * h.z;
  };
  // Along-ray coordinate t = (p - o) . dir over the box: exactly [t_lo, t_hi]
  // (dir_ is zero without a ray, so t = 0 and the ray is the point o).
  const double tc = glm::dot(d, dir_);
  const double ts = support(dir_);
  const double t_lo = tc - ts, t_hi = tc + ts;
  // Distance to the pointing line is convex, so its tangent plane at the centre
  // bounds it from below: r(p) >= r(c) + u . (p - c) >= r(c) - support(u), u the unit
  // vector from the line to c. The distance to the ray (a half-line) is at least that,
  // and at least |p - o| >= dist when the whole box lies behind the wand.
  const glm::dvec3 q = d - tc * dir_;
  const double rq = length(q);
  double r_lo = rq > 0.0 ? std::max(rq - support(q) / rq, 0.0) : 0.0;
  if (t_hi <= 0.0) r_lo = std::max(r_lo, dist);
  // Cone: r <= near + slope * max(t, 0), so no point qualifies when even the box's
  // largest t leaves it outside. A tiny margin keeps rounding on the safe side.
  const double slack = 1e-12 * (std::abs(tc) + rq + h.x + h.y + h.z);
  if (r_lo - slack > near_ + slope_ * std::max(t_hi, 0.0)) return kInf;
  // |p - o|^2 = t^2 + r_line^2 >= max(t_lo, 0)^2 + r_lo^2, and |p - o| >= dist.
  const double tl = std::max(t_lo, 0.0);
  double bound = std::max(dist, base::det::sqrt(tl * tl + r_lo * r_lo)) + weight_ * r_lo;
  // The rating itself is convex (a norm plus the distance to a convex set), so its
  // tangent plane at the centre is a global lower bound too: gradient d/|d| plus
  // weight * (c - nearest ray point) / (ray distance), the latter q (t > 0) or d.
  const double dc = length(d);
  const double rc = tc > 0.0 ? rq : dc;  // SpotlightRating::ray_distance(d)
  glm::dvec3 g = dc > 0.0 ? d * (1.0 / dc) : glm::dvec3(0.0);
  if (rc > 0.0) g += (tc > 0.0 ? q : d) * (weight_ / rc);
  bound = std::max(bound, dc + weight_ * rc - support(g));
  return std::max(bound - slack * (1.0 + weight_) - 1e-12 * bound, 0.0);
}

VertexPick pick_spotlight(const SpatialGrid& grid, const Spotlight& spotlight) {
  const SpotlightRating rate(spotlight);
  // The vertices along the pointing ray first: their rating is about the distance to
  // the surface, so the best-first search below starts with a tight bound and prunes
  // almost every cell it would otherwise open. Same answer either way.
  SpatialGrid::Best seed;
  if (rate.has_direction())
    grid.scan_ray(rate.origin(), rate.direction(), rate.max_distance(), rate, seed);
  const SpatialGrid::Best b = grid.search(
      rate, [&](glm::dvec3 lo, glm::dvec3 hi) { return rate.box_bound(lo, hi); }, glm::dvec3(0.0),
      0.0, seed);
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

bool intersect_triangle(glm::dvec3 o, glm::dvec3 dir, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
                        double& t, double& u, double& v) {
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

// ---- FaceGrid ------------------------------------------------------------------------
namespace imc::mesh {
namespace {
constexpr int kFaceCoordLimit = 1 << 20;
}  // namespace

FaceGrid::FaceGrid(float cell_size)
    : cell_(cell_size > 0.0f && cell_size < 1e30f ? cell_size : 1.0f),
      inv_cell_(1.0 / static_cast<double>(cell_)) {}

std::uint64_t FaceGrid::key(glm::ivec3 c) {
  auto u = [](int v) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v + kFaceCoordLimit)) & 0x1FFFFF;
  };
  return (u(c.x) << 42) | (u(c.y) << 21) | u(c.z);
}

std::vector<std::uint32_t>* FaceGrid::bucket(glm::ivec3 c) {
  const auto it = cells_.find(key(c));
  return it == cells_.end() ? nullptr : &it->second;
}

const std::vector<std::uint32_t>* FaceGrid::bucket(glm::ivec3 c) const {
  const auto it = cells_.find(key(c));
  return it == cells_.end() ? nullptr : &it->second;
}

void FaceGrid::clear() {
  ranges_.clear();
  cells_.clear();
  large_.clear();
  occupied_lo_ = glm::ivec3(0);
  occupied_hi_ = glm::ivec3(-1);
  count_ = 0;
}

void FaceGrid::remove(FaceId f) {
  if (f.idx >= ranges_.size() || !ranges_[f.idx].present) return;
  Range& r = ranges_[f.idx];
  auto erase = [&](std::vector<std::uint32_t>& v) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (v[k] == f.idx) {
        v[k] = v.back();
        v.pop_back();
        return;
      }
    }
  };
  if (r.large) {
    erase(large_);
  } else {
    for (int z = r.lo.z; z <= r.hi.z; ++z) {
      for (int y = r.lo.y; y <= r.hi.y; ++y) {
        for (int x = r.lo.x; x <= r.hi.x; ++x) {
          if (std::vector<std::uint32_t>* b = bucket({x, y, z})) erase(*b);
        }
      }
    }
  }
  r = Range{};
  --count_;
}

void FaceGrid::insert(const Mesh& mesh, FaceId f) {
  remove(f);
  if (!mesh.is_live(f)) return;
  if (f.idx >= ranges_.size()) ranges_.resize(static_cast<std::size_t>(f.idx) + 1);
  const auto v = mesh.face_vertices(f);
  glm::dvec3 lo(mesh.position(v[0])), hi = lo;
  for (int k = 1; k < 3; ++k) {
    lo = glm::min(lo, glm::dvec3(mesh.position(v[k])));
    hi = glm::max(hi, glm::dvec3(mesh.position(v[k])));
  }
  // A margin of 1e-6 cells keeps faces on a cell boundary in both cells, so DDA
  // rounding can never step past them.
  const double margin = 1e-6 * cell_;
  Range r;
  r.present = true;
  bool finite = true;
  for (int k = 0; k < 3; ++k) {
    const double a = std::floor((lo[k] - margin) * inv_cell_);
    const double b = std::floor((hi[k] + margin) * inv_cell_);
    if (!(a >= -kFaceCoordLimit && b < kFaceCoordLimit)) {
      finite = false;
      break;
    }
    r.lo[k] = static_cast<int>(a);
    r.hi[k] = static_cast<int>(b);
  }
  const glm::dvec3 span = finite ? glm::dvec3(r.hi - r.lo + 1) : glm::dvec3(0.0);
  r.large = !finite || span.x * span.y * span.z > kMaxCells;
  ranges_[f.idx] = r;
  ++count_;
  if (r.large) {
    large_.push_back(f.idx);
    return;
  }
  for (int z = r.lo.z; z <= r.hi.z; ++z) {
    for (int y = r.lo.y; y <= r.hi.y; ++y) {
      for (int x = r.lo.x; x <= r.hi.x; ++x) cells_[key({x, y, z})].push_back(f.idx);
    }
  }
  if (occupied_hi_.x < occupied_lo_.x) {
    occupied_lo_ = r.lo;
    occupied_hi_ = r.hi;
  } else {
    occupied_lo_ = glm::min(occupied_lo_, r.lo);
    occupied_hi_ = glm::max(occupied_hi_, r.hi);
  }
}

void FaceGrid::rebuild(const Mesh& mesh) {
  clear();
  for (std::uint32_t f = 0; f < mesh.face_slots(); ++f) insert(mesh, FaceId(f));
}

void FaceGrid::update(const Mesh& mesh, ChangeCursor& cursor) {
  const Changes ch = mesh.changes_since(cursor);
  if (ch.everything) {
    rebuild(mesh);
    return;
  }
  for (const FaceId f : ch.faces) insert(mesh, f);  // removes dead ones
  for (const VertexId v : ch.vertices) {
    if (!mesh.is_live(v)) continue;
    mesh.for_each_outgoing(v, [&](HalfEdgeId h) { insert(mesh, mesh.face(h)); });
  }
}

RayHit FaceGrid::raycast(const Mesh& mesh, glm::vec3 origin, glm::vec3 direction,
                         double max_t) const {
  RayHit hit;
  const glm::dvec3 o(origin);
  const glm::dvec3 d(direction);
  auto test = [&](std::uint32_t f) {
    const auto v = mesh.face_vertices(FaceId(f));
    double t = 0.0, u = 0.0, w = 0.0;
    if (!intersect_triangle(o, d, glm::dvec3(mesh.position(v[0])), glm::dvec3(mesh.position(v[1])),
                            glm::dvec3(mesh.position(v[2])), t, u, w)) {
      return;
    }
    if (t <= max_t && (t < hit.t || (t == hit.t && f < hit.face.idx))) {
      hit.face = FaceId(f);
      hit.t = t;
      hit.u = u;
      hit.v = w;
    }
  };
  for (const std::uint32_t f : large_) test(f);
  if (occupied_hi_.x >= occupied_lo_.x && d != glm::dvec3(0.0)) {
    // Clip the ray to the occupied box (slabs), then walk its cells in order.
    const double h = cell_;
    const glm::dvec3 box_lo = glm::dvec3(occupied_lo_) * h;
    const glm::dvec3 box_hi = glm::dvec3(occupied_hi_ + 1) * h;
    double t0 = 0.0;
    double t1 = max_t;
    for (int k = 0; k < 3 && t0 <= t1; ++k) {
      if (d[k] == 0.0) {
        if (o[k] < box_lo[k] || o[k] > box_hi[k]) t0 = kInf;
        continue;
      }
      double a = (box_lo[k] - o[k]) / d[k];
      double b = (box_hi[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 <= t1 && t0 < kInf) {
      const glm::dvec3 p = o + t0 * d;
      glm::ivec3 c;
      glm::ivec3 step;
      glm::dvec3 t_max;
      glm::dvec3 t_delta;
      for (int k = 0; k < 3; ++k) {
        const double cell = std::floor(p[k] * inv_cell_);
        c[k] = std::clamp(
            static_cast<int>(std::clamp(cell, -2.0 * kFaceCoordLimit, 2.0 * kFaceCoordLimit)),
            occupied_lo_[k], occupied_hi_[k]);
        if (d[k] > 0.0) {
          step[k] = 1;
          t_max[k] = ((c[k] + 1) * h - o[k]) / d[k];
          t_delta[k] = h / d[k];
        } else if (d[k] < 0.0) {
          step[k] = -1;
          t_max[k] = (c[k] * h - o[k]) / d[k];
          t_delta[k] = -h / d[k];
        } else {
          step[k] = 0;
          t_max[k] = kInf;
          t_delta[k] = kInf;
        }
      }
      double t_enter = t0;
      const glm::ivec3 extent = occupied_hi_ - occupied_lo_;
      const long long max_steps =
          3LL + extent.x + extent.y + extent.z;  // a ray crosses each slab once
      for (long long s = 0; s <= max_steps && t_enter <= t1 && t_enter <= hit.t && t_enter < kInf;
           ++s) {
        if (const std::vector<std::uint32_t>* b = bucket(c)) {
          for (const std::uint32_t f : *b) test(f);
        }
        const int axis =
            t_max.x <= t_max.y ? (t_max.x <= t_max.z ? 0 : 2) : (t_max.y <= t_max.z ? 1 : 2);
        t_enter = t_max[axis];
        c[axis] += step[axis];
        t_max[axis] += t_delta[axis];
        if (c[axis] < occupied_lo_[axis] || c[axis] > occupied_hi_[axis]) break;
      }
    }
  }
  if (hit.face.is_valid()) hit.position = surface_point(mesh, hit.face, hit.u, hit.v);
  return hit;
}

}  // namespace imc::mesh
