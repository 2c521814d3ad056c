// Colour-keeping quadric simplification (see simplify.h and docs/simplify.md).
#include "mesh/simplify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "base/det_math.h"
#include "mesh/operations.h"

namespace imc::mesh {

namespace {

constexpr int kChannels = 4;  // RGBA (also the landscape's four blend weights)

// Hoppe's quadric over x = (v, s), v the position (relative to the bounding-box
// centre), s the scaled colour:
//   Q(v, s) = v'Kv + 2 bv.v + c + sum_j (alpha s_j^2 - 2 s_j G_j.v + 2 bs_j s_j).
// Its 7x7 matrix is [K, -G'; -G, alpha I]: the identity block is why it is smaller
// than Garland and Heckbert's full 7D quadric, and sums keep that shape.
struct Quadric {
  std::array<double, 6> k{};  // K: xx xy xz yy yz zz
  std::array<glm::dvec3, kChannels> g{};
  glm::dvec3 bv{0.0};
  std::array<double, kChannels> bs{};
  double alpha = 0.0;
  double c = 0.0;

  void add(const Quadric& o) {
    for (int i = 0; i < 6; ++i) k[static_cast<std::size_t>(i)] += o.k[static_cast<std::size_t>(i)];
    for (std::size_t j = 0; j < kChannels; ++j) {
      g[j] += o.g[j];
      bs[j] += o.bs[j];
    }
    bv += o.bv;
    alpha += o.alpha;
    c += o.c;
  }
  // w (n.v + d)^2 for a unit or weighted plane normal n.
  void add_plane(glm::dvec3 n, double d, double w) {
    k[0] += w * n.x * n.x;
    k[1] += w * n.x * n.y;
    k[2] += w * n.x * n.z;
    k[3] += w * n.y * n.y;
    k[4] += w * n.y * n.z;
    k[5] += w * n.z * n.z;
    bv += (w * d) * n;
    c += w * d * d;
  }
  [[nodiscard]] glm::dvec3 kv(glm::dvec3 v) const {
    return {k[0] * v.x + k[1] * v.y + k[2] * v.z, k[1] * v.x + k[3] * v.y + k[4] * v.z,
            k[2] * v.x + k[4] * v.y + k[5] * v.z};
  }
  [[nodiscard]] double geometric(glm::dvec3 v) const {
    return glm::dot(v, kv(v)) + 2.0 * glm::dot(bv, v) + c;
  }
  [[nodiscard]] double cost(glm::dvec3 v, const std::array<double, kChannels>& s) const {
    double e = geometric(v);
    for (std::size_t j = 0; j < kChannels; ++j)
      e += alpha * s[j] * s[j] - 2.0 * s[j] * glm::dot(g[j], v) + 2.0 * bs[j] * s[j];
    return e;
  }
  // The colour minimising Q for a fixed position.
  [[nodiscard]] std::array<double, kChannels> best_color(glm::dvec3 v) const {
    std::array<double, kChannels> s{};
    if (alpha > 0.0)
      for (std::size_t j = 0; j < kChannels; ++j) s[j] = (glm::dot(g[j], v) - bs[j]) / alpha;
    return s;
  }
};

// Solves the symmetric 3x3 system A x = r by Gaussian elimination with partial
// pivoting; false when a pivot is below 1e-9 of the largest diagonal entry (a flat or
// straight neighbourhood: the optimum is not unique).
bool solve3(std::array<double, 9> a, glm::dvec3 r, glm::dvec3& x) {
  double rr[3] = {r.x, r.y, r.z};
  const double scale = std::max({std::fabs(a[0]), std::fabs(a[4]), std::fabs(a[8])});
  if (!(scale > 0.0)) return false;
  for (int col = 0; col < 3; ++col) {
    int piv = col;
    for (int row = col + 1; row < 3; ++row)
      if (std::fabs(a[static_cast<std::size_t>(row * 3 + col)]) >
          std::fabs(a[static_cast<std::size_t>(piv * 3 + col)]))
        piv = row;
    const double p = a[static_cast<std::size_t>(piv * 3 + col)];
    if (!(std::fabs(p) > 1e-9 * scale)) return false;
    if (piv != col) {
      for (int k = 0; k < 3; ++k)
        std::swap(a[static_cast<std::size_t>(piv * 3 + k)],
                  a[static_cast<std::size_t>(col * 3 + k)]);
      std::swap(rr[piv], rr[col]);
    }
    for (int row = col + 1; row < 3; ++row) {
      const double f = a[static_cast<std::size_t>(row * 3 + col)] / p;
      for (int k = col; k < 3; ++k)
        a[static_cast<std::size_t>(row * 3 + k)] -= f * a[static_cast<std::size_t>(col * 3 + k)];
      rr[row] -= f * rr[col];
    }
  }
  double out[3];
  for (int row = 2; row >= 0; --row) {
    double s = rr[row];
    for (int k = row + 1; k < 3; ++k) s -= a[static_cast<std::size_t>(row * 3 + k)] * out[k];
    out[row] = s / a[static_cast<std::size_t>(row * 3 + row)];
  }
  x = {out[0], out[1], out[2]};
  return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
}

// The position minimising Q over position and colour (the colour eliminated: the
// Schur complement K - G'G/alpha), or over position alone.
bool optimal_position(const Quadric& q, bool with_color, glm::dvec3& v) {
  std::array<double, 9> a{q.k[0], q.k[1], q.k[2], q.k[1], q.k[3], q.k[4], q.k[2], q.k[4], q.k[5]};
  glm::dvec3 r = -q.bv;
  if (with_color && q.alpha > 0.0) {
    for (std::size_t j = 0; j < kChannels; ++j) {
      const glm::dvec3 gj = q.g[j];
      const double inv = 1.0 / q.alpha;
      const double gv[3] = {gj.x, gj.y, gj.z};
      for (int r0 = 0; r0 < 3; ++r0)
        for (int c0 = 0; c0 < 3; ++c0)
          a[static_cast<std::size_t>(r0 * 3 + c0)] -= gv[r0] * gv[c0] * inv;
      r -= gj * (q.bs[j] * inv);
    }
  }
  return solve3(a, r, v);
}

// What a collapse of a half-edge would do and cost.
struct Candidate {
  bool allowed = false;
  double cost = 0.0;
  glm::dvec3 position{0.0};  // relative to the centre
  glm::vec4 color{1.0f};
  glm::vec2 uv{0.0f};
};

class Simplifier {
 public:
  Simplifier(Mesh& mesh, const SimplifyOptions& o) : m_(mesh), o_(o) {}
  SimplifyStats run();

 private:
  struct Entry {
    double cost;
    std::uint32_t halfedge;
    std::uint32_t stamp_a, stamp_b;
    bool is_fallback;  // the other direction, pushed after this edge's best was refused
    // The heap's top is the largest: the largest is the smallest cost, then id.
    bool operator<(const Entry& e) const {
      if (cost != e.cost) return cost > e.cost;
      return halfedge > e.halfedge;
    }
  };
  void setup();
  void add_face_quadric(FaceId f);
  void add_feature_quadric(HalfEdgeId h);
  [[nodiscard]] glm::dvec3 rel(VertexId v) const { return glm::dvec3(m_.position(v)) - centre_; }
  [[nodiscard]] std::uint32_t sharp_edges_at(VertexId v) const;
  [[nodiscard]] Candidate evaluate(HalfEdgeId h, const Quadric& q) const;
  [[nodiscard]] Quadric edge_quadric(HalfEdgeId h) const {
    Quadric q = q_[m_.origin(h).idx];
    q.add(q_[m_.target(h).idx]);
    return q;
  }
  [[nodiscard]] glm::vec4 color_of(const std::array<double, kChannels>& s) const;
  [[nodiscard]] bool keeps_input_orientation(HalfEdgeId h, glm::vec3 p) const;
  void push(HalfEdgeId h, const Candidate& c, bool is_fallback);
  void push_edge(HalfEdgeId h);
  void push_around(VertexId v);
  void fill_queue();
  bool collapse(const Entry& e);

  Mesh& m_;
  const SimplifyOptions& o_;
  glm::dvec3 centre_{0.0};
  double color_scale_ = 1.0;  // s = color_scale_ * colour
  std::vector<Quadric> q_;
  // A vertex's stamp changes with every collapse into it, to a value no vertex had
  // before, so an entry names its two vertices as they were when it was pushed even
  // after its half-edge's origin moved to another vertex.
  std::vector<std::uint32_t> stamp_;
  std::uint32_t clock_ = 0;
  // Per face slot: the input face's normal. A collapse may turn each face only so far
  // (collapse_edge's one-ring check); this bounds the sum of those turns.
  std::vector<glm::dvec3> input_normal_;
  // A binary heap (std::push_heap / pop_heap, as std::priority_queue would do it).
  std::vector<Entry> queue_;
  SimplifyStats stats_;
  CollapseOptions collapse_options_;
};

void Simplifier::setup() {
  glm::dvec3 lo(0.0), hi(0.0);
  bool first = true;
  for (std::uint32_t i = 0; i < m_.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m_.is_live(v)) continue;
    const glm::dvec3 p(m_.position(v));
    lo = first ? p : glm::min(lo, p);
    hi = first ? p : glm::max(hi, p);
    first = false;
  }
  centre_ = (lo + hi) * 0.5;
  const double diag = base::det::sqrt(glm::dot(hi - lo, hi - lo));
  color_scale_ = o_.color_weight * (diag > 0.0 ? diag : 1.0);
  q_.assign(m_.vertex_slots(), Quadric{});
  stamp_.assign(m_.vertex_slots(), 0);
  input_normal_.assign(m_.face_slots(), glm::dvec3(0.0));
  for (std::uint32_t i = 0; i < m_.face_slots(); ++i) {
    if (!m_.is_live(FaceId(i))) continue;
    const auto v = m_.face_vertices(FaceId(i));
    input_normal_[i] = glm::cross(rel(v[1]) - rel(v[0]), rel(v[2]) - rel(v[0]));
  }
  for (std::uint32_t i = 0; i < m_.face_slots(); ++i)
    if (m_.is_live(FaceId(i))) add_face_quadric(FaceId(i));
  for (std::uint32_t i = 0; i < m_.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (m_.is_live(h) && (m_.is_border(h) || m_.is_sharp(h))) add_feature_quadric(h);
  }
  collapse_options_.allow_border = true;
  collapse_options_.slide_sharp = true;
  collapse_options_.min_normal_cos = o_.min_normal_cos;
}

// The face's plane and, with colour, its linear colour field s(p) = g.p + d (g in the
// plane, equal to the corner colours at the corners), each weighted by the area.
void Simplifier::add_face_quadric(FaceId f) {
  const auto v = m_.face_vertices(f);
  const glm::dvec3 p0 = rel(v[0]), p1 = rel(v[1]), p2 = rel(v[2]);
  const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
  const glm::dvec3 cr = glm::cross(e1, e2);
  const double len = base::det::sqrt(glm::dot(cr, cr));
  if (!(len > 0.0)) return;  // zero area: contributes nothing either way
  const double area = 0.5 * len;
  const glm::dvec3 n = cr / len;
  Quadric q;
  q.add_plane(n, -glm::dot(n, p0), area);
  if (o_.use_color) {
    const double a11 = glm::dot(e1, e1), a12 = glm::dot(e1, e2), a22 = glm::dot(e2, e2);
    const double det = a11 * a22 - a12 * a12;
    const glm::vec4 c0 = m_.color(v[0]), c1 = m_.color(v[1]), c2 = m_.color(v[2]);
    for (std::size_t j = 0; j < kChannels; ++j) {
      const int jj = static_cast<int>(j);
      const double s0 = color_scale_ * c0[jj], s1 = color_scale_ * c1[jj],
                   s2 = color_scale_ * c2[jj];
      const double r1 = s1 - s0, r2 = s2 - s0;
      const double al = (a22 * r1 - a12 * r2) / det, be = (a11 * r2 - a12 * r1) / det;
      const glm::dvec3 grad = e1 * al + e2 * be;
      const double d = s0 - glm::dot(grad, p0);
      q.add_plane(grad, d, area);  // the (g.v + d)^2 part
      q.g[j] = grad * area;
      q.bs[j] = -d * area;
    }
    q.alpha = area;
  }
  for (VertexId x : v) q_[x.idx].add(q);
}

// A plane through a sharp or border edge, perpendicular to the face beside it: moving
// off the line costs, sliding along it does not.
void Simplifier::add_feature_quadric(HalfEdgeId h) {
  const VertexId a = m_.origin(h), b = m_.target(h);
  const glm::dvec3 pa = rel(a), pb = rel(b), pc = rel(m_.origin(m_.prev(h)));
  const glm::dvec3 e = pb - pa;
  const glm::dvec3 fn = glm::cross(e, pc - pa);
  const glm::dvec3 pn = glm::cross(e, fn);
  const double l = base::det::sqrt(glm::dot(pn, pn));
  if (!(l > 0.0)) return;
  const glm::dvec3 n = pn / l;
  Quadric q;
  q.add_plane(n, -glm::dot(n, pa), o_.feature_weight * glm::dot(e, e));
  q_[a.idx].add(q);
  q_[b.idx].add(q);
}

std::uint32_t Simplifier::sharp_edges_at(VertexId v) const {
  std::uint32_t n = 0;
  HalfEdgeId last;
  m_.for_each_outgoing(v, [&](HalfEdgeId g) {
    n += m_.is_sharp(g) ? 1 : 0;
    last = g;
  });
  if (last.is_valid() && m_.is_border(m_.halfedge(v)) && m_.is_sharp(m_.prev(last))) ++n;
  return n;
}

glm::vec4 Simplifier::color_of(const std::array<double, kChannels>& s) const {
  glm::vec4 c;
  for (std::size_t j = 0; j < kChannels; ++j)
    c[static_cast<int>(j)] = static_cast<float>(std::clamp(s[j] / color_scale_, 0.0, 1.0));
  return c;
}

// The collapse of h = a->b into b: where b goes (the quadric optimum, else the best of
// a, b and the midpoint; b itself when b is on a feature or the edge slides along
// one), its colour, and the summed quadric's error there. Not allowed when a is on a
// feature the edge does not slide along (collapse_edge checks the rest).
Candidate Simplifier::evaluate(HalfEdgeId h, const Quadric& q) const {
  Candidate out;
  const VertexId a = m_.origin(h), b = m_.target(h);
  const bool edge_border = m_.is_border(h), edge_sharp = m_.is_sharp(h);
  const std::uint32_t sharp_a = m_.sharp_halfedge_count() ? sharp_edges_at(a) : 0;
  if (edge_sharp && sharp_a != 2) return out;  // a is a line's end or crossing
  if (!edge_sharp && sharp_a > 0) return out;
  if (!edge_border && m_.is_border(a)) return out;
  const bool pinned = edge_border || edge_sharp || m_.is_border(b) ||
                      (m_.sharp_halfedge_count() && sharp_edges_at(b) > 0);
  const glm::dvec3 pa = rel(a), pb = rel(b);
  auto score = [&](glm::dvec3 v, double& cost) {
    cost = o_.use_color ? q.cost(v, q.best_color(v)) : q.geometric(v);
  };
  glm::dvec3 best = pb;
  double best_cost = 0.0;
  score(pb, best_cost);
  if (!pinned) {
    glm::dvec3 opt;
    const double len2 = glm::dot(pb - pa, pb - pa);
    const glm::dvec3 mid = (pa + pb) * 0.5;
    std::array<glm::dvec3, 3> tries{pa, mid, pb};
    std::size_t n = 2;
    // An optimum farther than the edge length from its midpoint is an ill-conditioned
    // solve (a nearly flat neighbourhood), not a better place.
    if (optimal_position(q, o_.use_color, opt) && glm::dot(opt - mid, opt - mid) <= len2) {
      tries[2] = opt;
      n = 3;
    }
    for (std::size_t i = 0; i < n; ++i) {
      double c = 0.0;
      score(tries[i], c);
      if (c < best_cost) {
        best_cost = c;
        best = tries[i];
      }
    }
  }
  out.allowed = true;
  out.cost = std::max(best_cost, 0.0);
  out.position = best;
  // The share of the way from a to b the new position lies at (for uv, and for the
  // colour of the plain quadric).
  const glm::dvec3 e = pb - pa;
  const double e2 = glm::dot(e, e);
  const double t = e2 > 0.0 ? std::clamp(glm::dot(best - pa, e) / e2, 0.0, 1.0) : 1.0;
  const float tf = static_cast<float>(t);
  out.uv = m_.uv(a) * (1.0f - tf) + m_.uv(b) * tf;
  out.color =
      o_.use_color ? color_of(q.best_color(best)) : m_.color(a) * (1.0f - tf) + m_.color(b) * tf;
  return out;
}

// Every face that survives the collapse of h with the merged vertex at p still faces
// the way its input face did, within min_input_normal_cos, so no sequence of
// collapses turns a face over or up on edge against the input surface.
bool Simplifier::keeps_input_orientation(HalfEdgeId h, glm::vec3 p) const {
  const FaceId f0 = m_.face(h), f1 = m_.is_border(h) ? FaceId{} : m_.face(m_.mate(h));
  const glm::dvec3 pd = glm::dvec3(p) - centre_;
  const double min_cos2 = static_cast<double>(o_.min_input_normal_cos) * o_.min_input_normal_cos;
  bool ok = true;
  for (const VertexId v : {m_.origin(h), m_.target(h)}) {
    m_.for_each_outgoing(v, [&](HalfEdgeId g) {
      const FaceId f = m_.face(g);
      if (!ok || f == f0 || f == f1) return;
      const glm::dvec3 x = rel(m_.target(g)), y = rel(m_.origin(m_.prev(g)));
      const glm::dvec3 n = glm::cross(x - pd, y - pd), n0 = input_normal_[f.idx];
      const double d = glm::dot(n, n0);
      ok = d > 0.0 && d * d >= min_cos2 * glm::dot(n, n) * glm::dot(n0, n0);
    });
  }
  return ok;
}

void Simplifier::push(HalfEdgeId h, const Candidate& c, bool is_fallback) {
  queue_.push_back(
      {c.cost, h.idx, stamp_[m_.origin(h).idx], stamp_[m_.target(h).idx], is_fallback});
  std::push_heap(queue_.begin(), queue_.end());
}

// One entry per edge: its cheaper allowed direction (ties to the lower half-edge id).
void Simplifier::push_edge(HalfEdgeId h) {
  const Quadric q = edge_quadric(h);
  const Candidate c = evaluate(h, q);
  const HalfEdgeId mt = m_.mate(h);
  if (!mt.is_valid()) {
    if (c.allowed) push(h, c, false);
    return;
  }
  const Candidate d = evaluate(mt, q);
  if (c.allowed && (!d.allowed || c.cost < d.cost || (c.cost == d.cost && h.idx < mt.idx)))
    push(h, c, false);
  else if (d.allowed)
    push(mt, d, false);
}

// Every edge at v.
void Simplifier::push_around(VertexId v) {
  HalfEdgeId last;
  m_.for_each_outgoing(v, [&](HalfEdgeId g) {
    push_edge(g);
    last = g;
  });
  if (last.is_valid() && m_.is_border(m_.halfedge(v))) push_edge(m_.prev(last));
}

void Simplifier::fill_queue() {
  queue_.clear();
  for (std::uint32_t i = 0; i < m_.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (m_.is_live(h) && (!m_.mate(h).is_valid() || h.idx < m_.mate(h).idx)) push_edge(h);
  }
}

// Applies an entry if it still describes the mesh (its vertices unchanged since it
// was pushed) and collapse_edge agrees.
bool Simplifier::collapse(const Entry& e) {
  const HalfEdgeId h(e.halfedge);
  if (!m_.is_live(h)) return false;
  const VertexId a = m_.origin(h), b = m_.target(h);
  if (stamp_[a.idx] != e.stamp_a || stamp_[b.idx] != e.stamp_b) return false;
  const Quadric q = edge_quadric(h);
  const Candidate c = evaluate(h, q);
  const glm::dvec3 world = c.position + centre_;
  const glm::vec3 p(static_cast<float>(world.x), static_cast<float>(world.y),
                    static_cast<float>(world.z));
  // Pinned positions are b's own bits (collapse_edge compares them exactly).
  const glm::vec3 target = c.position == rel(b) ? m_.position(b) : p;
  if (!keeps_input_orientation(h, target) ||
      collapse_edge(m_, h, target, collapse_options_) != OpStatus::ok) {
    ++stats_.refused;
    const HalfEdgeId mt = m_.mate(h);
    if (!e.is_fallback && mt.is_valid()) {
      const Candidate d = evaluate(mt, q);
      if (d.allowed) push(mt, d, true);
    }
    return false;
  }
  m_.set_color(b, c.color);
  m_.set_uv(b, c.uv);
  q_[b.idx].add(q_[a.idx]);
  stamp_[b.idx] = ++clock_;
  stamp_[a.idx] = ++clock_;
  ++stats_.collapses;
  stats_.max_cost = std::max(stats_.max_cost, c.cost);
  push_around(b);
  return true;
}

// Rounds of the queue: a candidate refused once (a fold-over, the link condition) may
// become possible after its neighbours changed, so an emptied queue is refilled while
// the last round collapsed anything.
SimplifyStats Simplifier::run() {
  stats_.faces_before = m_.face_count();
  setup();
  bool progress = true;
  while (m_.face_count() > o_.target_faces && progress) {
    progress = false;
    ++stats_.passes;
    fill_queue();
    while (!queue_.empty() && m_.face_count() > o_.target_faces) {
      std::pop_heap(queue_.begin(), queue_.end());
      const Entry e = queue_.back();
      queue_.pop_back();
      if (collapse(e)) progress = true;
    }
  }
  stats_.faces_after = m_.face_count();
  stats_.target_reached = m_.face_count() <= o_.target_faces;
  return stats_;
}

base::Error refused(std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, "simplify", {}, std::move(why)};
}

}  // namespace

base::Result<SimplifyStats> simplify(Mesh& mesh, const SimplifyOptions& options) {
  if (options.target_faces == 0) return refused("target of 0 faces (must be at least 1)");
  if (options.target_faces > mesh.face_count()) {
    return refused("target of " + std::to_string(options.target_faces) +
                   " faces exceeds the mesh's " + std::to_string(mesh.face_count()));
  }
  if (!(options.color_weight > 0.0) || !std::isfinite(options.color_weight))
    return refused("color_weight must be finite and > 0");
  if (!(options.feature_weight >= 0.0) || !std::isfinite(options.feature_weight))
    return refused("feature_weight must be finite and >= 0");
  if (!(options.min_normal_cos >= -1.0f) || !(options.min_normal_cos <= 1.0f))
    return refused("min_normal_cos must be in [-1, 1]");
  if (!(options.min_input_normal_cos >= 0.0f) || !(options.min_input_normal_cos <= 1.0f))
    return refused("min_input_normal_cos must be in [0, 1]");
  Simplifier s(mesh, options);
  return s.run();
}

}  // namespace imc::mesh
