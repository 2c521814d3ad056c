// Edge split / collapse / flip and center_vertex (see operations.h).
#include "mesh/operations.h"

#include <algorithm>
#include <array>
#include <vector>

namespace imc::mesh {

namespace {

glm::vec3 tri_normal(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  return glm::cross(b - a, c - a);
}

// true when n1 stays within the cosine bound of n0 and is not degenerate.
bool keeps_orientation(glm::vec3 n0, glm::vec3 n1, float min_cos) {
  const float l1 = glm::dot(n1, n1);
  const float l0 = glm::dot(n0, n0);
  if (!(l1 > 0.0f) || !(l0 > 0.0f)) return false;
  // Scale-free degeneracy guard: the new face keeps at least 1e-6 of the old area.
  if (l1 < 1e-12f * l0) return false;
  const float d = glm::dot(n0, n1);
  if (!(d > 0.0f)) return false;
  // d >= min_cos * |n0| |n1|, compared squared (d > 0 here).
  return min_cos <= 0.0f || d * d >= min_cos * min_cos * l0 * l1;
}

// A vertex's neighbours in a fixed inline buffer (valences above 48 spill to the heap),
// so can_collapse, run on every short edge of a clean-up, allocates nothing.
class Neighbours {
 public:
  Neighbours(const Mesh& m, VertexId v) {
    m.for_each_neighbor(v, [&](VertexId w) {
      if (n_ < small_.size())
        small_[n_] = w;
      else
        more_.push_back(w);
      ++n_;
    });
  }
  [[nodiscard]] std::size_t size() const { return n_; }
  [[nodiscard]] VertexId operator[](std::size_t i) const {
    return i < small_.size() ? small_[i] : more_[i - small_.size()];
  }
  [[nodiscard]] bool contains(VertexId x) const {
    for (std::size_t i = 0; i < n_; ++i)
      if ((*this)[i] == x) return true;
    return false;
  }

 private:
  std::array<VertexId, 48> small_;
  std::vector<VertexId> more_;
  std::size_t n_ = 0;
};

bool has_sharp_edge(const Mesh& m, VertexId v, HalfEdgeId except_edge) {
  if (m.sharp_halfedge_count() == 0) return false;
  bool sharp = false;
  HalfEdgeId last;
  const HalfEdgeId ex_mate = except_edge.is_valid() ? m.mate(except_edge) : HalfEdgeId{};
  auto is_except = [&](HalfEdgeId g) {
    return g == except_edge || (ex_mate.is_valid() && g == ex_mate);
  };
  m.for_each_outgoing(v, [&](HalfEdgeId g) {
    if (m.is_sharp(g) && !is_except(g)) sharp = true;
    last = g;
  });
  if (last.is_valid() && m.is_border(m.halfedge(v))) {
    const HalfEdgeId in = m.prev(last);  // the incoming border edge
    if (m.is_sharp(in) && !is_except(in)) sharp = true;
  }
  return sharp;
}

std::uint32_t count_sharp(const Mesh& m, VertexId v) {
  if (m.sharp_halfedge_count() == 0) return 0;
  std::uint32_t n = 0;
  HalfEdgeId last;
  m.for_each_outgoing(v, [&](HalfEdgeId g) {
    n += m.is_sharp(g) ? 1 : 0;
    last = g;
  });
  if (last.is_valid() && m.is_border(m.halfedge(v)) && m.is_sharp(m.prev(last))) ++n;
  return n;
}

// Faces around v other than f0/f1 keep their orientation when v moves to p.
bool fan_keeps_orientation(const Mesh& m, VertexId v, glm::vec3 p, FaceId f0, FaceId f1,
                           float min_cos) {
  bool ok = true;
  m.for_each_outgoing(v, [&](HalfEdgeId g) {
    if (!ok) return;
    const FaceId f = m.face(g);
    if (f == f0 || f == f1) return;
    const glm::vec3 x = m.position(m.target(g)), y = m.position(m.origin(m.prev(g)));
    ok = keeps_orientation(tri_normal(m.position(v), x, y), tri_normal(p, x, y), min_cos);
  });
  return ok;
}

}  // namespace

const char* describe(OpStatus s) {
  switch (s) {
    case OpStatus::ok:
      return "ok";
    case OpStatus::not_live:
      return "element does not exist";
    case OpStatus::border:
      return "border is protected";
    case OpStatus::sharp:
      return "sharp edge is protected";
    case OpStatus::link_condition:
      return "link condition violated (would be non-manifold)";
    case OpStatus::degenerate:
      return "result would be degenerate";
    case OpStatus::fold_over:
      return "a face would fold over";
    case OpStatus::too_long:
      return "an edge would become too long";
    case OpStatus::edge_exists:
      return "the flipped edge already exists";
  }
  return "unknown";
}

float edge_length(const Mesh& m, HalfEdgeId h) {
  return glm::length(m.position(m.target(h)) - m.position(m.origin(h)));
}

bool is_feature(const Mesh& m, VertexId v) {
  return m.is_border(v) || has_sharp_edge(m, v, {});
}

glm::vec3 vertex_normal(const Mesh& m, VertexId v) {
  glm::vec3 n(0.0f);
  const glm::vec3 p = m.position(v);
  m.for_each_outgoing(v, [&](HalfEdgeId g) {
    n += tri_normal(p, m.position(m.target(g)), m.position(m.origin(m.prev(g))));
  });
  const float l = glm::length(n);
  return l > 0.0f ? n / l : glm::vec3(0.0f);
}

// ---- split -------------------------------------------------------------------------

VertexId split_edge(Mesh& m, HalfEdgeId h, float t) {
  const VertexId a = m.origin(h), b = m.target(h);
  const HalfEdgeId hn = m.next(h), hp = m.prev(h);
  const VertexId c = m.origin(hp);
  const HalfEdgeId mt = m.mate(h);
  const bool sharp = m.is_sharp(h);

  const VertexId v = m.new_vertex();
  const float s = 1.0f - t;
  m.set_position(v, m.position(a) * s + m.position(b) * t);
  m.set_color(v, m.color(a) * s + m.color(b) * t);
  m.set_uv(v, m.uv(a) * s + m.uv(b) * t);

  // Face (a,b,c) -> (a,v,c) keeps h (now a->v) and hp; new face (v,b,c).
  const FaceId f0 = m.face(h);
  const FaceId g0 = m.new_face();
  const HalfEdgeId vc = m.new_halfedge(), vb = m.new_halfedge(), cv = m.new_halfedge();
  m.link_triangle(f0, h, vc, hp, a, v, c);
  m.link_triangle(g0, vb, hn, cv, v, b, c);
  m.set_mate(vc, cv);
  m.set_mate(cv, vc);
  m.set_sharp_flag(vb, sharp);
  if (mt.is_valid()) {
    // Face (b,a,d) -> (b,v,d) keeps mt (now b->v) and its prev; new face (v,a,d).
    const HalfEdgeId mn = m.next(mt), mp = m.prev(mt);
    const VertexId d = m.origin(mp);
    const FaceId f1 = m.face(mt);
    const FaceId g1 = m.new_face();
    const HalfEdgeId vd = m.new_halfedge(), va = m.new_halfedge(), dv = m.new_halfedge();
    m.link_triangle(f1, mt, vd, mp, b, v, d);
    m.link_triangle(g1, va, mn, dv, v, a, d);
    m.set_mate(vd, dv);
    m.set_mate(dv, vd);
    m.set_mate(h, va);
    m.set_mate(va, h);
    m.set_mate(vb, mt);
    m.set_mate(mt, vb);
    m.set_sharp_flag(va, sharp);
  }
  m.adjust_outgoing(v, vb);
  // hn (b->c) moved to the new face but still starts at b: b's outgoing stays valid.
  return v;
}

// ---- collapse ----------------------------------------------------------------------

OpStatus can_collapse(const Mesh& m, HalfEdgeId h, glm::vec3 p, const CollapseOptions& o) {
  if (!m.is_live(h)) return OpStatus::not_live;
  const VertexId a = m.origin(h), b = m.target(h);
  const HalfEdgeId mt = m.mate(h);
  const bool edge_border = !mt.is_valid();
  const bool edge_sharp = m.is_sharp(h);
  if (edge_border && !o.allow_border) return OpStatus::border;
  const bool sliding = edge_sharp && o.slide_sharp && count_sharp(m, a) == 2;
  if (edge_sharp && !o.allow_sharp && !sliding) return OpStatus::sharp;
  if (!edge_border && (m.is_border(a) || (m.is_border(b) && p != m.position(b))))
    return OpStatus::border;
  if (edge_border && p != m.position(b)) return OpStatus::border;
  if (!sliding && has_sharp_edge(m, a, edge_sharp ? h : HalfEdgeId{})) return OpStatus::sharp;
  if (edge_sharp && count_sharp(m, a) > 2) return OpStatus::sharp;
  if (has_sharp_edge(m, b, {}) && p != m.position(b)) return OpStatus::sharp;

  const VertexId c = m.origin(m.prev(h));
  const VertexId d = edge_border ? VertexId{} : m.origin(m.prev(mt));
  // Link condition: the common neighbours of a and b are exactly the apexes.
  const Neighbours na(m, a), nb(m, b);
  std::uint32_t common = 0;
  for (std::size_t i = 0; i < na.size(); ++i) {
    const VertexId x = na[i];
    if (!nb.contains(x)) continue;
    if (x != c && x != d) return OpStatus::link_condition;
    ++common;
  }
  if (common != (edge_border ? 1u : 2u)) return OpStatus::link_condition;
  // Degrees after the collapse.
  for (VertexId x : {c, d}) {
    if (!x.is_valid()) continue;
    if (m.degree(x) < (m.is_border(x) ? 3u : 4u)) return OpStatus::degenerate;
  }
  const std::uint32_t merged =
      static_cast<std::uint32_t>(na.size() + nb.size()) - (edge_border ? 3u : 4u);
  if (merged < ((m.is_border(a) || m.is_border(b)) ? 2u : 3u)) return OpStatus::degenerate;
  // Edge lengths at the merged vertex.
  if (o.max_edge_length < std::numeric_limits<float>::infinity()) {
    const float max2 = o.max_edge_length * o.max_edge_length;
    for (const Neighbours* list : {&na, &nb}) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const VertexId x = (*list)[i];
        if (x == a || x == b) continue;
        const glm::vec3 e = m.position(x) - p;
        if (glm::dot(e, e) > max2) return OpStatus::too_long;
      }
    }
  }
  const FaceId f0 = m.face(h), f1 = edge_border ? FaceId{} : m.face(mt);
  if (!fan_keeps_orientation(m, a, p, f0, f1, o.min_normal_cos) ||
      !fan_keeps_orientation(m, b, p, f0, f1, o.min_normal_cos)) {
    return OpStatus::fold_over;
  }
  return OpStatus::ok;
}

OpStatus collapse_edge(Mesh& m, HalfEdgeId h, glm::vec3 p, const CollapseOptions& o) {
  const OpStatus s = can_collapse(m, h, p, o);
  if (s != OpStatus::ok) return s;
  const VertexId a = m.origin(h), b = m.target(h);
  const HalfEdgeId h1 = m.next(h), h2 = m.prev(h);
  const HalfEdgeId o1 = m.mate(h1), o2 = m.mate(h2);
  const VertexId c = m.origin(h2);
  const HalfEdgeId mt = m.mate(h);
  HalfEdgeId m1, m2, p1, p2;
  VertexId d;
  if (mt.is_valid()) {
    m1 = m.next(mt);
    m2 = m.prev(mt);
    p1 = m.mate(m1);
    p2 = m.mate(m2);
    d = m.origin(m2);
  }
  std::array<HalfEdgeId, 64> small;
  std::vector<HalfEdgeId> big;
  std::size_t n_out = 0;
  m.for_each_outgoing(a, [&](HalfEdgeId g) {
    if (g == h || g == m1) return;
    if (n_out < small.size())
      small[n_out] = g;
    else
      big.push_back(g);
    ++n_out;
  });
  for (std::size_t i = 0; i < std::min(n_out, small.size()); ++i) m.set_origin(small[i], b);
  for (HalfEdgeId g : big) m.set_origin(g, b);

  auto merge = [&](HalfEdgeId x, HalfEdgeId y, bool sharp) {
    if (x.is_valid()) {
      m.set_mate(x, y);
      m.set_sharp_flag(x, sharp);
    }
    if (y.is_valid()) {
      m.set_mate(y, x);
      m.set_sharp_flag(y, sharp);
    }
  };
  merge(o1, o2, m.is_sharp(h1) || m.is_sharp(h2));
  if (mt.is_valid()) merge(p1, p2, m.is_sharp(m1) || m.is_sharp(m2));

  m.delete_face(m.face(h));
  if (mt.is_valid()) m.delete_face(m.face(mt));
  for (HalfEdgeId g : {h, h1, h2, mt, m1, m2}) {
    if (g.is_valid()) m.delete_halfedge(g);
  }
  m.delete_vertex(a);
  m.set_position(b, p);

  m.adjust_outgoing(b, o2.is_valid() ? o2 : (p2.is_valid() ? p2 : m.next(o1)));
  m.adjust_outgoing(c, o1.is_valid() ? o1 : m.next(o2));
  if (d.is_valid()) m.adjust_outgoing(d, p1.is_valid() ? p1 : m.next(p2));
  return OpStatus::ok;
}

// ---- flip --------------------------------------------------------------------------

OpStatus can_flip(const Mesh& m, HalfEdgeId h, float min_cos) {
  if (!m.is_live(h)) return OpStatus::not_live;
  const HalfEdgeId mt = m.mate(h);
  if (!mt.is_valid()) return OpStatus::border;
  if (m.is_sharp(h)) return OpStatus::sharp;
  const VertexId a = m.origin(h), b = m.target(h);
  const VertexId c = m.origin(m.prev(h)), d = m.origin(m.prev(mt));
  if (c == d) return OpStatus::degenerate;
  if (m.find_halfedge(c, d).is_valid() || m.find_halfedge(d, c).is_valid())
    return OpStatus::edge_exists;
  if (m.degree(a) < (m.is_border(a) ? 3u : 4u) || m.degree(b) < (m.is_border(b) ? 3u : 4u)) {
    return OpStatus::degenerate;
  }
  const glm::vec3 pa = m.position(a), pb = m.position(b), pc = m.position(c), pd = m.position(d);
  const glm::vec3 n0 = tri_normal(pa, pd, pc), n1 = tri_normal(pb, pc, pd);
  const glm::vec3 old = tri_normal(pa, pb, pc) + tri_normal(pb, pa, pd);
  if (!keeps_orientation(n0, n1, min_cos) || !keeps_orientation(old, n0, 0.0f) ||
      !keeps_orientation(old, n1, 0.0f)) {
    return OpStatus::fold_over;
  }
  return OpStatus::ok;
}

OpStatus flip_edge(Mesh& m, HalfEdgeId h, float min_cos) {
  const OpStatus s = can_flip(m, h, min_cos);
  if (s != OpStatus::ok) return s;
  const HalfEdgeId mt = m.mate(h);
  const HalfEdgeId h1 = m.next(h), h2 = m.prev(h), m1 = m.next(mt), m2 = m.prev(mt);
  const VertexId a = m.origin(h), b = m.target(h), c = m.origin(h2), d = m.origin(m2);
  const FaceId f0 = m.face(h), f1 = m.face(mt);
  m.link_triangle(f0, h, h2, m1, d, c, a);
  m.link_triangle(f1, mt, m2, h1, c, d, b);
  m.adjust_outgoing(a, m1);
  m.adjust_outgoing(b, h1);
  return OpStatus::ok;
}

bool flip_improves_valence(const Mesh& m, HalfEdgeId h) {
  const HalfEdgeId mt = m.mate(h);
  if (!mt.is_valid()) return false;
  const std::array<VertexId, 4> v{m.origin(h), m.target(h), m.origin(m.prev(h)),
                                  m.origin(m.prev(mt))};
  const std::array<int, 4> delta{-1, -1, 1, 1};
  int before = 0, after = 0;
  for (int i = 0; i < 4; ++i) {
    const int target = m.is_border(v[i]) ? 4 : 6;
    const int dev = static_cast<int>(m.degree(v[i])) - target;
    before += dev * dev;
    after += (dev + delta[i]) * (dev + delta[i]);
  }
  return after < before;
}

bool flip_improves_delaunay(const Mesh& m, HalfEdgeId h) {
  const HalfEdgeId mt = m.mate(h);
  if (!mt.is_valid()) return false;
  const glm::vec3 pa = m.position(m.origin(h)), pb = m.position(m.target(h));
  const glm::vec3 pc = m.position(m.origin(m.prev(h))), pd = m.position(m.origin(m.prev(mt)));
  auto cot = [](glm::vec3 apex, glm::vec3 x, glm::vec3 y) {
    const glm::vec3 u = x - apex, w = y - apex;
    const float s = glm::length(glm::cross(u, w));
    return s > 0.0f ? glm::dot(u, w) / s : -1e30f;
  };
  return cot(pc, pa, pb) + cot(pd, pa, pb) < -1e-6f;
}

// ---- centre --------------------------------------------------------------------------

OpStatus center_vertex(Mesh& m, VertexId v, float weight) {
  if (!m.is_live(v) || m.is_isolated(v)) return OpStatus::not_live;
  if (m.is_border(v)) return OpStatus::border;
  if (has_sharp_edge(m, v, {})) return OpStatus::sharp;
  glm::vec3 sum(0.0f);
  std::uint32_t n = 0;
  m.for_each_neighbor(v, [&](VertexId w) {
    sum += m.position(w);
    ++n;
  });
  const glm::vec3 p = m.position(v);
  const glm::vec3 normal = vertex_normal(m, v);
  const glm::vec3 dlt = sum / static_cast<float>(n) - p;
  const glm::vec3 tangential = dlt - normal * glm::dot(normal, dlt);
  const glm::vec3 q = p + tangential * weight;
  if (q == p) return OpStatus::ok;
  if (!fan_keeps_orientation(m, v, q, {}, {}, 0.0f)) return OpStatus::fold_over;
  m.set_position(v, q);
  return OpStatus::ok;
}

}  // namespace imc::mesh
