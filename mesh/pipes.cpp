// Pipe growth: each segment heads for the target with its direction clamped to the
// max turn (rotation of the previous direction towards the wanted one in their common
// plane, from base::det::cos / base::det::sin of the limit), a ring frame carried along by
// parallel transport (projection of the previous frame vector), and ring vertices at
// base::det::sincos(2 pi j / sides). Faces are added strip by strip in an order where every
// face shares an edge with the one before (see connect), so add_face never sees a
// non-manifold vertex.
#include "mesh/pipes.h"

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "base/det_math.h"
#include "mesh/pipes_detail.h"

namespace imc::mesh {
namespace {

constexpr std::uint32_t kMaxSides = 1024;
constexpr std::size_t kMaxPipes = 1u << 16;
constexpr std::uint32_t kMaxSegmentsPerStep = 4096;  // one call adds at most this many rings

// A pipe call's refusal of its arguments: "pipe: point must be finite".
base::Error bad_argument(const char* who, std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, who, {}, std::move(why)};
}

std::string num(float x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(glm::vec4 v) {
  return finite(glm::vec3(v)) && std::isfinite(v.w);
}

std::optional<base::Error> check_params(const PipeParams& p) {
  if (!std::isfinite(p.segment_length_m) || !(p.segment_length_m > 0.0f))
    return bad_argument("pipe",
                        "segment_length_m must be finite and > 0, got " + num(p.segment_length_m));
  if (!(p.max_turn_rad > 0.0f && p.max_turn_rad <= static_cast<float>(base::det::kHalfPi)))
    return bad_argument("pipe", "max_turn_rad must be in (0, pi/2], got " + num(p.max_turn_rad));
  if (p.min_sides < 3 || p.min_sides > p.max_sides || p.max_sides > kMaxSides)
    return bad_argument(
        "pipe", "sides must satisfy 3 <= min_sides <= max_sides <= " + std::to_string(kMaxSides) +
                    ", got " + std::to_string(p.min_sides) + ".." + std::to_string(p.max_sides));
  if (p.max_segments_per_step == 0 || p.max_segments_per_step > kMaxSegmentsPerStep)
    return bad_argument("pipe", "max_segments_per_step must be in [1, " +
                                    std::to_string(kMaxSegmentsPerStep) + "], got " +
                                    std::to_string(p.max_segments_per_step));
  if (!std::isfinite(p.end_snap_m) || p.end_snap_m < 0.0f)
    return bad_argument("pipe", "end_snap_m must be finite and >= 0, got " + num(p.end_snap_m));
  return std::nullopt;
}

}  // namespace

namespace pipe_detail {

// A unit vector perpendicular to unit t: the axis t is least aligned with (ties: the
// lower axis), made orthogonal.
glm::vec3 any_perpendicular(glm::vec3 t) {
  const glm::vec3 a = glm::abs(t);
  const glm::vec3 e = a.x <= a.y && a.x <= a.z ? glm::vec3(1, 0, 0)
                      : a.y <= a.z             ? glm::vec3(0, 1, 0)
                                               : glm::vec3(0, 0, 1);
  return glm::normalize(e - glm::dot(e, t) * t);
}

glm::vec3 transport(glm::vec3 x, glm::vec3 t) {
  const glm::vec3 p = x - glm::dot(x, t) * t;
  const float len = glm::length(p);
  return len > 1e-6f ? p / len : any_perpendicular(t);
}

}  // namespace pipe_detail

namespace {
using pipe_detail::any_perpendicular;
using pipe_detail::transport;

// `want` if within the turn limit of `u`, else u turned by exactly the limit towards it.
glm::vec3 clamp_turn(glm::vec3 u, glm::vec3 want, float cos_max, float sin_max) {
  const float c = glm::dot(u, want);
  if (c >= cos_max) return want;
  glm::vec3 perp = want - c * u;
  const float len = glm::length(perp);
  perp = len > 1e-12f ? perp / len : any_perpendicular(u);
  return glm::normalize(cos_max * u + sin_max * perp);
}

std::uint32_t sides_for(float radius, const PipeParams& p) {
  const double n = std::floor(base::det::kTwoPi * radius / p.segment_length_m + 0.5);
  if (!(n >= p.min_sides)) return p.min_sides;
  if (n > p.max_sides) return p.max_sides;
  return static_cast<std::uint32_t>(n);
}

}  // namespace

namespace pipe_detail {

std::vector<VertexId> make_ring(Mesh& mesh, const Pipe& pipe, glm::vec3 c, glm::vec3 x, glm::vec3 t,
                                std::int32_t index, float segment_m) {
  const glm::vec3 y = glm::cross(t, x);
  const float v = static_cast<float>(index) * segment_m /
                  (static_cast<float>(base::det::kTwoPi) * pipe.radius_m);
  std::vector<VertexId> ring(pipe.sides);
  for (std::uint32_t j = 0; j < pipe.sides; ++j) {
    const auto sc = base::det::sincos(base::det::kTwoPi * j / pipe.sides);
    const glm::vec3 offset = static_cast<float>(sc.cos) * x + static_cast<float>(sc.sin) * y;
    ring[j] = mesh.add_vertex(c + pipe.radius_m * offset);
    mesh.set_color(ring[j], pipe.color);
    mesh.set_uv(ring[j], {static_cast<float>(j) / static_cast<float>(pipe.sides), v});
  }
  return ring;
}

}  // namespace pipe_detail

namespace {
using pipe_detail::make_ring;

base::Result<std::uint32_t> add(Mesh& mesh, VertexId a, VertexId b, VertexId c) {
  auto r = mesh.add_face(a, b, c);
  if (!r) return base::Error(r.error()).within("pipe");
  return 1u;
}

// Ring a (lower centreline index) to ring b: faces A_j = (a_j, a_j+1, b_j+1) and
// B_j = (a_j, b_j+1, b_j). They form the cycle B_0 A_0 B_1 A_1 ...; adding them along
// it, the face added last must not be the middle one of a new ring vertex's three, or
// that vertex would briefly touch two separate fans (add_face refuses that). So when
// a is the old ring the order is A_0 B_1 A_1 ... A_n-1 B_0, when b is: B_1 A_1 ... B_0 A_0.
base::Result<std::uint32_t> connect(Mesh& mesh, const std::vector<VertexId>& a,
                                    const std::vector<VertexId>& b, bool a_is_old) {
  const std::size_t n = a.size();
  auto face_a = [&](std::size_t j) { return add(mesh, a[j % n], a[(j + 1) % n], b[(j + 1) % n]); };
  auto face_b = [&](std::size_t j) { return add(mesh, a[j % n], b[(j + 1) % n], b[j % n]); };
  for (std::size_t j = 0; j < n; ++j) {
    auto first = a_is_old ? face_a(j) : face_b(j + 1);
    if (!first) return first;
    auto second = a_is_old ? face_b(j + 1) : face_a(j + 1);
    if (!second) return second;
  }
  return static_cast<std::uint32_t>(2 * n);
}

}  // namespace

namespace pipe_detail {

// Closes an end ring with a fan around a new vertex at c: (cap, r_j+1, r_j) at the
// front, (cap, r_j, r_j+1) at the back, so the cap faces away from the pipe.
base::Result<VertexId> add_cap(Mesh& mesh, const Pipe& pipe, const std::vector<VertexId>& ring,
                               glm::vec3 c, PipeSide side) {
  const VertexId cap = mesh.add_vertex(c);
  mesh.set_color(cap, pipe.color);
  const std::size_t n = ring.size();
  for (std::size_t j = 0; j < n; ++j) {
    const VertexId p = ring[j], q = ring[(j + 1) % n];
    auto f = side == PipeSide::front ? add(mesh, cap, q, p) : add(mesh, cap, p, q);
    if (!f) return f.error();
  }
  return cap;
}

// The cap of an end if it is still the ring and cap this file made, else invalid.
VertexId intact_cap(const Mesh& mesh, const PipeEnd& end, PipeSide side) {
  const std::size_t n = end.ring.size();
  if (n < 3) return {};
  for (VertexId v : end.ring)
    if (!mesh.is_live(v)) return {};
  // The cap-side half-edge of ring edge j: r_j+1 -> r_j at the front, r_j -> r_j+1 at the back.
  auto cap_side = [&](std::size_t j) {
    const VertexId p = end.ring[j], q = end.ring[(j + 1) % n];
    return side == PipeSide::front ? mesh.find_halfedge(q, p) : mesh.find_halfedge(p, q);
  };
  const HalfEdgeId h0 = cap_side(0);
  if (!h0.is_valid()) return {};
  const VertexId cap = mesh.target(mesh.next(h0));
  if (mesh.degree(cap) != n) return {};
  for (std::size_t j = 0; j < n; ++j) {
    const HalfEdgeId h = cap_side(j);
    if (!h.is_valid() || mesh.is_border(h) || mesh.target(mesh.next(h)) != cap) return {};
  }
  return cap;
}

// Deletes an intact end's cap, leaving its ring a border loop.
void remove_cap(Mesh& mesh, const PipeEnd& end, VertexId cap, PipeSide side) {
  const std::size_t n = end.ring.size();
  std::vector<HalfEdgeId> border(n);  // the ring's outgoing half-edge that becomes border
  for (std::size_t j = 0; j < n; ++j) {
    const VertexId p = end.ring[j], q = end.ring[(j + 1) % n], o = end.ring[(j + n - 1) % n];
    border[j] = side == PipeSide::front ? mesh.find_halfedge(p, q) : mesh.find_halfedge(p, o);
  }
  std::vector<FaceId> faces;
  mesh.for_each_outgoing(cap, [&](HalfEdgeId h) { faces.push_back(mesh.face(h)); });
  for (FaceId f : faces) {
    for (HalfEdgeId h : mesh.face_halfedges(f))
      if (mesh.origin(h) != cap && mesh.target(h) != cap) mesh.set_mate(mesh.mate(h), HalfEdgeId());
    for (HalfEdgeId h : mesh.face_halfedges(f)) mesh.delete_halfedge(h);
    mesh.delete_face(f);
  }
  mesh.delete_vertex(cap);
  for (std::size_t j = 0; j < n; ++j) mesh.adjust_outgoing(end.ring[j], border[j]);
}

}  // namespace pipe_detail

using pipe_detail::add_cap;
using pipe_detail::intact_cap;
using pipe_detail::remove_cap;

glm::vec3 end_point(const Pipe& pipe, PipeSide side) {
  if (pipe.centreline.empty()) return glm::vec3(0.0f);
  return side == PipeSide::front ? pipe.centreline.front() : pipe.centreline.back();
}

glm::vec3 end_direction(const Pipe& pipe, PipeSide side) {
  const std::size_t n = pipe.centreline.size();
  if (n < 2) return glm::vec3(0.0f);
  const glm::vec3 d = side == PipeSide::front ? pipe.centreline[0] - pipe.centreline[1]
                                              : pipe.centreline[n - 1] - pipe.centreline[n - 2];
  const float len = glm::length(d);
  return len > 0.0f ? d / len : glm::vec3(0.0f);
}

VertexId end_cap(const Mesh& mesh, const Pipe& pipe, PipeSide side) {
  return intact_cap(mesh, side == PipeSide::front ? pipe.front : pipe.back, side);
}

std::optional<PipeEndRef> nearest_end(const PipeSet& set, glm::vec3 point, float threshold_m) {
  std::optional<PipeEndRef> best;
  float best_d = threshold_m;
  for (std::uint32_t i = 0; i < set.pipes.size(); ++i) {
    const Pipe& p = set.pipes[i];
    if (p.centreline.empty()) continue;
    for (PipeSide side : {PipeSide::front, PipeSide::back}) {
      if (side == PipeSide::front && p.centreline.size() < 2) continue;
      const float d = glm::length(point - end_point(p, side));
      if (d <= best_d && (!best || d < best_d)) {
        best = PipeEndRef{i, side};
        best_d = d;
      }
    }
  }
  return best;
}

base::Result<PipeEndRef> start_pipe(PipeSet& set, glm::vec3 point, float radius_m, glm::vec4 color,
                                    const PipeParams& params) {
  if (auto e = check_params(params)) return std::move(*e);
  if (!std::isfinite(radius_m) || !(radius_m > 0.0f))
    return bad_argument("pipe", "radius_m must be finite and > 0, got " + num(radius_m));
  if (!finite(point)) return bad_argument("pipe", "point must be finite");
  if (!finite(color)) return bad_argument("pipe", "color must be finite");
  if (set.pipes.size() >= kMaxPipes)
    return bad_argument("pipe", "at most " + std::to_string(kMaxPipes) + " pipes");
  Pipe p;
  p.centreline.push_back(point);
  p.radius_m = radius_m;
  p.color = glm::clamp(color, glm::vec4(0.0f), glm::vec4(1.0f));
  p.sides = sides_for(radius_m, params);
  set.pipes.push_back(std::move(p));
  return PipeEndRef{static_cast<std::uint32_t>(set.pipes.size() - 1), PipeSide::back};
}

base::Result<PipeEndRef> begin_stroke(PipeSet& set, glm::vec3 point, float radius_m,
                                      glm::vec4 color, const PipeParams& params) {
  if (auto e = check_params(params)) return std::move(*e);
  if (!finite(point)) return bad_argument("pipe", "point must be finite");
  if (auto end = nearest_end(set, point, params.end_snap_m)) return *end;
  return start_pipe(set, point, radius_m, color, params);
}

base::Result<std::uint32_t> extend_pipe(PipeSet& set, Mesh& mesh, PipeEndRef end, glm::vec3 target,
                                        const PipeParams& params) {
  if (auto e = check_params(params)) return std::move(*e);
  if (end.pipe >= set.pipes.size())
    return bad_argument("pipe", "no pipe " + std::to_string(end.pipe) + " (" +
                                    std::to_string(set.pipes.size()) + " pipes)");
  if (!finite(target)) return bad_argument("pipe", "target must be finite");
  Pipe& pipe = set.pipes[end.pipe];
  if (pipe.centreline.empty() || pipe.sides < 3)
    return bad_argument("pipe", "pipe " + std::to_string(end.pipe) + " is empty");
  const bool back = end.side == PipeSide::back;
  const float seg = params.segment_length_m;
  // base::det::sin/cos: base/det_math.h's own polynomials, bit-identical on every
  // compiler and OS (DESIGN.md §4), not libm.
  const float cos_max = base::det::cos(params.max_turn_rad),
              sin_max = base::det::sin(params.max_turn_rad);
  // Nothing changes unless at least one segment fits.
  if (!(glm::length(target - end_point(pipe, end.side)) >= seg)) return 0u;
  PipeEnd& pe = back ? pipe.back : pipe.front;
  const PipeSide other = back ? PipeSide::front : PipeSide::back;
  auto e_index = [&] {
    return back ? pipe.front_index + static_cast<std::int32_t>(pipe.centreline.size()) - 1
                : pipe.front_index;
  };
  std::uint32_t added = 0;
  while (added < params.max_segments_per_step) {
    const glm::vec3 e = end_point(pipe, end.side);
    const glm::vec3 to = target - e;
    const float dist = glm::length(to);
    if (!(dist >= seg)) break;
    const glm::vec3 out = end_direction(pipe, end.side);
    const glm::vec3 dir =
        out == glm::vec3(0.0f) ? to / dist : clamp_turn(out, to / dist, cos_max, sin_max);
    const glm::vec3 q = e + seg * dir;
    const glm::vec3 t = back ? dir : -dir;  // ring tangent: direction of increasing index
    if (added == 0) {
      // Open the end: a new (or broken) end starts as a capped ring at the end point.
      const VertexId cap = pipe.centreline.size() > 1 ? intact_cap(mesh, pe, end.side) : VertexId();
      if (cap.is_valid()) {
        remove_cap(mesh, pe, cap, end.side);
      } else {
        const glm::vec3 x =
            pipe.centreline.size() == 1 ? any_perpendicular(t) : transport(pe.frame_x, t);
        std::vector<VertexId> ring = make_ring(mesh, pipe, e, x, t, e_index(), seg);
        auto start_cap = add_cap(mesh, pipe, ring, e, other);
        if (!start_cap) return start_cap.error();
        pe = PipeEnd{std::move(ring), x};
        if (pipe.centreline.size() == 1) (back ? pipe.front : pipe.back) = pe;
      }
    }
    const glm::vec3 x = transport(pe.frame_x, t);
    std::vector<VertexId> ring =
        make_ring(mesh, pipe, q, x, t, back ? e_index() + 1 : e_index() - 1, seg);
    auto faces = back ? connect(mesh, pe.ring, ring, true) : connect(mesh, ring, pe.ring, false);
    if (!faces) return faces.error();
    if (back) {
      pipe.centreline.push_back(q);
    } else {
      pipe.centreline.insert(pipe.centreline.begin(), q);
      --pipe.front_index;
    }
    pe = PipeEnd{std::move(ring), x};
    ++added;
  }
  auto cap = add_cap(mesh, pipe, pe.ring, end_point(pipe, end.side), end.side);
  if (!cap) return cap.error();
  return added;
}

}  // namespace imc::mesh
