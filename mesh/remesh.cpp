// Local dynamic tessellation and global remeshing (see remesh.h).
#include "mesh/remesh.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "mesh/id_set.h"
#include "mesh/operations.h"
#include "mesh/surface_projector.h"

namespace imc::mesh {

namespace {

HalfEdgeId edge_rep(const Mesh& m, HalfEdgeId h) {
  const HalfEdgeId mt = m.mate(h);
  return (mt.is_valid() && mt < h) ? mt : h;
}

float length2(const Mesh& m, HalfEdgeId h) {
  const glm::vec3 e = m.position(m.target(h)) - m.position(m.origin(h));
  return glm::dot(e, e);
}

struct Candidate {
  float len2;
  HalfEdgeId h;
};

// The vertices a pass works on: everything (global), or an ordered "active" list
// (local): the seeds in id order for the first pass, then the vertices the previous
// pass touched, in the order it touched them.
class Scope {
 public:
  explicit Scope(bool global) : global_(global) {}
  [[nodiscard]] bool global() const { return global_; }
  void set_seeds(std::span<const VertexId> seeds, const Mesh& m) {
    active_.clear();
    for (VertexId v : seeds)
      if (m.is_live(v)) active_.push_back(v);
    std::sort(active_.begin(), active_.end());
    active_.erase(std::unique(active_.begin(), active_.end()), active_.end());
  }
  // Next pass works on `touched` (deduplicated, first occurrence kept).
  void set_active(const std::vector<VertexId>& touched, const Mesh& m) {
    active_.clear();
    IdSet seen(touched.size());
    for (VertexId v : touched)
      if (m.is_live(v) && seen.insert(v.idx)) active_.push_back(v);
  }
  [[nodiscard]] bool empty() const { return !global_ && active_.empty(); }
  // Live vertices of the pass.
  void vertices(const Mesh& m, std::vector<VertexId>& out) const {
    out.clear();
    if (global_) {
      for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)
        if (m.is_live(VertexId(i))) out.push_back(VertexId(i));
      return;
    }
    for (VertexId v : active_)
      if (m.is_live(v)) out.push_back(v);
  }
  void edges(const Mesh& m, std::vector<HalfEdgeId>& out) const {
    if (global_) {
      out.clear();
      for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
        const HalfEdgeId h(i);
        if (m.is_live(h) && edge_rep(m, h) == h) out.push_back(h);
      }
      return;
    }
    edges_around(m, active_, out);
  }
  // One half-edge per edge touching `verts`, each edge once, by vertex then ccw
  // around it; an edge between two listed vertices appears at the first one.
  static void edges_around(const Mesh& m, const std::vector<VertexId>& verts,
                           std::vector<HalfEdgeId>& out) {
    out.clear();
    IdSet done(verts.size());
    for (VertexId v : verts) {
      if (!m.is_live(v) || !done.insert(v.idx)) continue;
      HalfEdgeId last;
      m.for_each_outgoing(v, [&](HalfEdgeId h) {
        if (!done.contains(m.target(h).idx)) out.push_back(edge_rep(m, h));
        last = h;
      });
      if (last.is_valid() && m.is_border(m.halfedge(v))) {
        const HalfEdgeId in = m.prev(last);
        if (!done.contains(m.origin(in).idx)) out.push_back(in);
      }
    }
  }

 private:
  bool global_;
  std::vector<VertexId> active_;
};

class Tessellator {
 public:
  Tessellator(Mesh& m, Scope& scope, std::uint64_t max_ops,
              std::vector<TessellationEvent>* events = nullptr)
      : m_(m), scope_(scope), max_ops_(max_ops), events_(events) {
    const TessellationParams& p = m.params();
    hi_ = p.split_ratio * p.edge_length;
    lo_ = p.collapse_ratio * p.edge_length;
    hi2_ = hi_ * hi_;
    lo2_ = lo_ * lo_;
    relax_ = p.relax_weight;
  }

  // One pass; returns the vertices it touched (created, merged, flipped around, moved).
  const std::vector<VertexId>& pass(bool relax_all) {
    touched_.clear();
    split_long();
    collapse_short();
    flip_valence();
    relax(relax_all);
    ++stats.passes;
    return touched_;
  }
  [[nodiscard]] bool out_of_budget() const { return ops_ >= max_ops_; }

  TessellationStats stats;

 private:
  bool spend() {
    if (ops_ >= max_ops_) {
      stats.capped = true;
      return false;
    }
    ++ops_;
    return true;
  }

  // Longest first (local) so results do not depend on discovery order; the global
  // pass works in id order, which is just as deterministic and needs no sort.
  void sort_candidates(std::vector<Candidate>& c, bool longest_first) {
    if (scope_.global()) return;
    std::sort(c.begin(), c.end(), [&](const Candidate& x, const Candidate& y) {
      if (x.len2 != y.len2) return longest_first ? x.len2 > y.len2 : x.len2 < y.len2;
      return x.h < y.h;
    });
  }

  // Round 1 looks at the pass's edges; later rounds only at the edges of the vertices
  // the previous round created (no other edge got longer).
  void split_long() {
    scope_.edges(m_, pass_edges_);
    edges_ = pass_edges_;
    for (int round = 0; round < 8; ++round) {
      cands_.clear();
      for (HalfEdgeId h : edges_) {
        if (!m_.is_live(h)) continue;
        const float l2 = length2(m_, h);
        if (l2 > hi2_) cands_.push_back({l2, h});
      }
      if (cands_.empty()) return;
      sort_candidates(cands_, true);
      created_.clear();
      for (const Candidate& c : cands_) {
        if (!m_.is_live(c.h) || length2(m_, c.h) <= hi2_) continue;
        if (!spend()) return;
        const VertexId ea = m_.origin(c.h), eb = m_.target(c.h);
        const VertexId v = split_edge(m_, c.h);
        if (events_ != nullptr) events_->push_back({TessellationEvent::Kind::split, v, ea, eb});
        if (!scope_.global()) fresh_.insert(v.idx);
        created_.push_back(v);
        touched_.push_back(v);
        ++stats.splits;
      }
      Scope::edges_around(m_, created_, edges_);
    }
  }

  // The pass's edges (ids stay valid through splits: a split edge keeps its id for
  // one half) plus the edges at the vertices the splits created.
  void collapse_short() {
    if (scope_.global()) {
      scope_.edges(m_, edges_);
    } else {
      edges_ = pass_edges_;
    }
    if (!scope_.global() && !touched_.empty()) {
      // Also the edges at the vertices this pass's splits created.
      Scope::edges_around(m_, touched_, extra_);
      edges_.insert(edges_.end(), extra_.begin(), extra_.end());
    }
    cands_.clear();
    for (HalfEdgeId h : edges_) {
      if (!m_.is_live(h)) continue;
      const float l2 = length2(m_, h);
      if (l2 < lo2_ && !m_.is_border(h) && !m_.is_sharp(h)) cands_.push_back({l2, h});
    }
    sort_candidates(cands_, false);
    CollapseOptions opt;
    opt.max_edge_length = hi_;
    for (const Candidate& c : cands_) {
      const HalfEdgeId h = c.h;
      if (!m_.is_live(h) || m_.is_border(h) || m_.is_sharp(h) || length2(m_, h) >= lo2_) continue;
      const VertexId a = m_.origin(h), b = m_.target(h);
      // A local clean-up never undoes its own splits (halves of a 4/3 L edge are
      // 2/3 L): edges at a vertex it created collapse only when below half the
      // collapse length. This is what lets a local clean-up converge.
      if ((fresh_.contains(a.idx) || fresh_.contains(b.idx)) && length2(m_, h) >= 0.25f * lo2_)
        continue;
      const bool fa = is_feature(m_, a), fb = is_feature(m_, b);
      if (fa && fb) continue;
      HalfEdgeId dir;
      glm::vec3 p;
      if (fa) {
        dir = m_.mate(h);  // b into a
        p = m_.position(a);
      } else if (fb) {
        dir = h;
        p = m_.position(b);
      } else {
        dir = a < b ? m_.mate(h) : h;  // the smaller id survives
        p = (m_.position(a) + m_.position(b)) * 0.5f;
      }
      if (can_collapse(m_, dir, p, opt) != OpStatus::ok) continue;
      if (!spend()) return;
      const VertexId keep = m_.target(dir), gone = m_.origin(dir);
      (void)collapse_edge(m_, dir, p, opt);
      if (events_ != nullptr)
        events_->push_back({TessellationEvent::Kind::collapse, gone, keep, VertexId{}});
      touched_.push_back(keep);
      ++stats.collapses;
    }
  }

  // Valence depends on connectivity only, so a local pass looks at the edges around
  // this pass's splits and collapses (a pure displacement changes no valence).
  void flip_valence() {
    if (scope_.global()) {
      scope_.edges(m_, edges_);
    } else {
      Scope::edges_around(m_, touched_, edges_);
    }
    // Global: degrees computed once and updated per flip (the same numbers
    // flip_improves_valence would walk for, at a quarter of the cost).
    const bool cached = scope_.global();
    if (cached) {
      degree_.assign(m_.vertex_slots(), 0);
      for (std::uint32_t i = 0; i < m_.vertex_slots(); ++i)
        if (m_.is_live(VertexId(i))) degree_[i] = static_cast<int>(m_.degree(VertexId(i)));
    }
    for (HalfEdgeId h : edges_) {
      if (!m_.is_live(h) || m_.is_border(h) || m_.is_sharp(h)) continue;
      const VertexId a = m_.origin(h), b = m_.target(h);
      const VertexId c = m_.origin(m_.prev(h)), d = m_.origin(m_.prev(m_.mate(h)));
      if (cached ? !improves_valence(a, b, c, d) : !flip_improves_valence(m_, h)) continue;
      if (can_flip(m_, h, 0.2f) != OpStatus::ok) continue;
      if (!spend()) return;
      (void)flip_edge(m_, h, 0.2f);
      if (cached) {
        --degree_[a.idx];
        --degree_[b.idx];
        ++degree_[c.idx];
        ++degree_[d.idx];
      }
      touched_.insert(touched_.end(), {a, b, c, d});
      ++stats.flips;
    }
  }

  // flip_improves_valence on cached degrees.
  bool improves_valence(VertexId a, VertexId b, VertexId c, VertexId d) const {
    const VertexId v[4] = {a, b, c, d};
    const int delta[4] = {-1, -1, 1, 1};
    int before = 0, after = 0;
    for (int i = 0; i < 4; ++i) {
      const int dev = degree_[v[i].idx] - (m_.is_border(v[i]) ? 4 : 6);
      before += dev * dev;
      after += (dev + delta[i]) * (dev + delta[i]);
    }
    return after < before;
  }

  // Global: every vertex. Local: only vertices whose connectivity changed, so the
  // sculpted shape is kept; moved vertices join the next pass.
  void relax(bool all) {
    if (all) {
      scope_.vertices(m_, verts_);
    } else {
      verts_.clear();
      IdSet seen(touched_.size());
      for (VertexId v : touched_)
        if (seen.insert(v.idx)) verts_.push_back(v);
    }
    for (VertexId v : verts_) {
      if (!m_.is_live(v) || m_.is_isolated(v)) continue;
      const glm::vec3 before = m_.position(v);
      if (center_vertex(m_, v, relax_) == OpStatus::ok && m_.position(v) != before) ++stats.centres;
    }
  }

  Mesh& m_;
  Scope& scope_;
  std::uint64_t max_ops_;
  std::vector<TessellationEvent>* events_;
  std::uint64_t ops_ = 0;
  float hi_ = 0, lo_ = 0, hi2_ = 0, lo2_ = 0, relax_ = 0;
  std::vector<HalfEdgeId> pass_edges_, edges_, extra_;
  std::vector<Candidate> cands_;
  std::vector<VertexId> verts_, created_;
  std::vector<VertexId> touched_;
  std::vector<int> degree_;
  IdSet fresh_;  // vertices created by this clean-up's splits (local only)
};

}  // namespace

TessellationStats tessellate(Mesh& mesh, std::span<const VertexId> seeds,
                             std::vector<TessellationEvent>* events) {
  Scope scope(false);
  scope.set_seeds(seeds, mesh);
  Tessellator t(mesh, scope, mesh.params().max_operations, events);
  const std::uint32_t passes = mesh.params().max_passes;
  for (std::uint32_t i = 0; i < passes && !scope.empty(); ++i) {
    const std::vector<VertexId>& touched = t.pass(false);
    if (touched.empty()) return t.stats;
    if (t.out_of_budget()) break;
    scope.set_active(touched, mesh);
  }
  // Still changing after the last allowed pass (or out of operations).
  t.stats.capped = scope.empty() ? t.stats.capped : true;
  return t.stats;
}

namespace {

// Moves the non-feature vertices to their closest points on `surface`; hints[v] keeps
// the triangle found for v last time (cost only: the answer does not depend on it).
std::uint32_t project(Mesh& m, const SurfaceProjector& surface, std::vector<std::uint32_t>& hints) {
  hints.resize(m.vertex_slots(), SurfaceProjector::kNoTriangle);
  std::uint32_t moved = 0;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v) || m.is_isolated(v) || is_feature(m, v)) continue;
    const glm::vec3 p = m.position(v);
    const SurfaceProjector::Hit h = surface.closest(glm::dvec3(p), hints[i]);
    if (h.triangle == SurfaceProjector::kNoTriangle) continue;
    hints[i] = h.triangle;
    const glm::vec3 q(h.point);
    if (q != p) {
      m.set_position(v, q);
      ++moved;
    }
  }
  return moved;
}

}  // namespace

TessellationStats remesh(Mesh& mesh, float edge_length, std::uint32_t iterations,
                         const RemeshOptions& options) {
  std::optional<SurfaceProjector> own;
  const SurfaceProjector* surface = nullptr;
  if (options.project) {
    if (options.surface == nullptr) own.emplace(mesh);
    surface = options.surface != nullptr ? options.surface : &*own;
  }
  TessellationParams p = mesh.params();
  p.edge_length = edge_length;
  mesh.set_params(p);
  Scope scope(true);
  const std::uint64_t budget =
      std::max<std::uint64_t>(p.max_operations, std::uint64_t{16} * mesh.face_count()) *
      std::max(1u, iterations);
  Tessellator t(mesh, scope, budget);
  std::vector<std::uint32_t> hints;
  for (std::uint32_t i = 0; i < iterations && !t.out_of_budget(); ++i) {
    (void)t.pass(true);
    if (surface != nullptr) t.stats.projected += project(mesh, *surface, hints);
  }
  return t.stats;
}

double edge_length_share(const Mesh& m, float lo, float hi) {
  const float L = m.params().edge_length;
  const float lo2 = lo * L * lo * L, hi2 = hi * L * hi * L;
  std::uint64_t in = 0, all = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (!m.is_live(h) || edge_rep(m, h) != h) continue;
    const float l2 = length2(m, h);
    ++all;
    in += (l2 >= lo2 && l2 <= hi2) ? 1 : 0;
  }
  return all == 0 ? 1.0 : static_cast<double>(in) / static_cast<double>(all);
}

}  // namespace imc::mesh
