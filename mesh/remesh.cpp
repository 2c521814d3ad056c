// Local dynamic tessellation and global remeshing (see remesh.h).
#include "mesh/remesh.h"

#include <algorithm>
#include <vector>

#include "mesh/operations.h"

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

// Membership-only set of vertex ids (open addressing). Never iterated, so its layout
// cannot leak into any order; cost is O(region), not O(mesh).
class IdSet {
 public:
  bool insert(std::uint32_t id) {
    if ((count_ + 1) * 2 > slots_.size()) grow();
    std::size_t i = probe(id);
    if (slots_[i] == id) return false;
    slots_[i] = id;
    ++count_;
    return true;
  }
  [[nodiscard]] bool contains(std::uint32_t id) const {
    if (slots_.empty()) return false;
    return slots_[probe(id)] == id;
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  [[nodiscard]] std::size_t probe(std::uint32_t id) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = (id * 0x9E3779B1u) & mask;
    while (slots_[i] != kEmpty && slots_[i] != id) i = (i + 1) & mask;
    return i;
  }
  void grow() {
    std::vector<std::uint32_t> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : old.size() * 2, kEmpty);
    count_ = 0;
    for (std::uint32_t id : old)
      if (id != kEmpty) insert(id);
  }
  std::vector<std::uint32_t> slots_;
  std::size_t count_ = 0;
};

// The vertices a clean-up works on: everything (global) or the seeds in id order
// followed by the vertices the clean-up created, in creation order.
class Scope {
 public:
  explicit Scope(bool global) : global_(global) {}
  void add(VertexId v) {
    if (!global_ && set_.insert(v.idx)) verts_.push_back(v);
  }
  void add_seeds(std::span<const VertexId> seeds, const Mesh& m) {
    std::vector<VertexId> sorted;
    for (VertexId v : seeds)
      if (m.is_live(v)) sorted.push_back(v);
    std::sort(sorted.begin(), sorted.end());
    for (VertexId v : sorted) add(v);
  }
  // Live vertices, in scope order.
  void vertices(const Mesh& m, std::vector<VertexId>& out) const {
    out.clear();
    if (global_) {
      for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)
        if (m.is_live(VertexId(i))) out.push_back(VertexId(i));
      return;
    }
    for (VertexId v : verts_)
      if (m.is_live(v)) out.push_back(v);
  }
  // One half-edge per edge touching the scope, each edge once: in id order (global),
  // or by scope vertex then ccw around it; an edge between two scope vertices is
  // listed at the one that comes first in the scope.
  void edges(const Mesh& m, std::vector<HalfEdgeId>& out) {
    out.clear();
    if (global_) {
      for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
        const HalfEdgeId h(i);
        if (m.is_live(h) && edge_rep(m, h) == h) out.push_back(h);
      }
      return;
    }
    done_ = IdSet{};
    for (VertexId v : verts_) {
      if (!m.is_live(v)) continue;
      HalfEdgeId last;
      m.for_each_outgoing(v, [&](HalfEdgeId h) {
        if (!done_.contains(m.target(h).idx)) out.push_back(edge_rep(m, h));
        last = h;
      });
      if (last.is_valid() && m.is_border(m.halfedge(v))) {
        const HalfEdgeId in = m.prev(last);
        if (!done_.contains(m.origin(in).idx)) out.push_back(in);
      }
      done_.insert(v.idx);
    }
  }
  [[nodiscard]] bool global() const { return global_; }

 private:
  bool global_;
  std::vector<VertexId> verts_;
  IdSet set_;
  IdSet done_;
};

class Tessellator {
 public:
  Tessellator(Mesh& m, Scope& scope, std::uint64_t max_ops)
      : m_(m), scope_(scope), max_ops_(max_ops) {
    const TessellationParams& p = m.params();
    hi_ = p.split_ratio * p.edge_length;
    lo_ = p.collapse_ratio * p.edge_length;
    hi2_ = hi_ * hi_;
    lo2_ = lo_ * lo_;
    relax_ = p.relax_weight;
  }

  // One pass; returns the number of topology edits.
  std::uint64_t pass(bool relax_all) {
    touched_.clear();
    const std::uint64_t before = ops_;
    split_long();
    collapse_short();
    flip_valence();
    relax(relax_all);
    ++stats.passes;
    return ops_ - before;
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

  void split_long() {
    for (int round = 0; round < 8; ++round) {
      scope_.edges(m_, edges_);
      cands_.clear();
      for (HalfEdgeId h : edges_) {
        const float l2 = length2(m_, h);
        if (l2 > hi2_) cands_.push_back({l2, h});
      }
      if (cands_.empty()) return;
      sort_candidates(cands_, true);
      for (const Candidate& c : cands_) {
        if (!m_.is_live(c.h) || length2(m_, c.h) <= hi2_) continue;
        if (!spend()) return;
        const VertexId v = split_edge(m_, c.h);
        scope_.add(v);
        if (!scope_.global()) fresh_.insert(v.idx);
        touched_.push_back(v);
        ++stats.splits;
      }
    }
  }

  void collapse_short() {
    scope_.edges(m_, edges_);
    cands_.clear();
    for (HalfEdgeId h : edges_) {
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
      if ((fresh_.contains(a.idx) || fresh_.contains(b.idx)) && length2(m_, h) >= 0.25f * lo2_) continue;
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
      const VertexId keep = m_.target(dir);
      (void)collapse_edge(m_, dir, p, opt);
      touched_.push_back(keep);
      ++stats.collapses;
    }
  }

  void flip_valence() {
    scope_.edges(m_, edges_);
    for (HalfEdgeId h : edges_) {
      if (!m_.is_live(h) || m_.is_border(h) || m_.is_sharp(h)) continue;
      if (!flip_improves_valence(m_, h)) continue;
      if (can_flip(m_, h, 0.2f) != OpStatus::ok) continue;
      if (!spend()) return;
      const VertexId a = m_.origin(h), b = m_.target(h);
      const VertexId c = m_.origin(m_.prev(h)), d = m_.origin(m_.prev(m_.mate(h)));
      (void)flip_edge(m_, h, 0.2f);
      touched_.insert(touched_.end(), {a, b, c, d});
      ++stats.flips;
    }
  }

  void relax(bool all) {
    if (all) {
      scope_.vertices(m_, verts_);
    } else {
      verts_ = touched_;
      std::sort(verts_.begin(), verts_.end());
      verts_.erase(std::unique(verts_.begin(), verts_.end()), verts_.end());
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
  std::uint64_t ops_ = 0;
  float hi_ = 0, lo_ = 0, hi2_ = 0, lo2_ = 0, relax_ = 0;
  std::vector<HalfEdgeId> edges_;
  std::vector<Candidate> cands_;
  std::vector<VertexId> verts_;
  std::vector<VertexId> touched_;
  IdSet fresh_;  // vertices created by this clean-up's splits (local only)
};

}  // namespace

TessellationStats tessellate(Mesh& mesh, std::span<const VertexId> seeds) {
  Scope scope(false);
  scope.add_seeds(seeds, mesh);
  Tessellator t(mesh, scope, mesh.params().max_operations);
  const std::uint32_t passes = mesh.params().max_passes;
  for (std::uint32_t i = 0; i < passes; ++i) {
    if (t.pass(false) == 0) return t.stats;
    if (t.out_of_budget()) break;
  }
  // Still changing after the last allowed pass (or out of operations).
  t.stats.capped = true;
  return t.stats;
}

TessellationStats remesh(Mesh& mesh, float edge_length, std::uint32_t iterations) {
  TessellationParams p = mesh.params();
  p.edge_length = edge_length;
  mesh.set_params(p);
  Scope scope(true);
  const std::uint64_t budget =
      std::max<std::uint64_t>(p.max_operations, std::uint64_t{16} * mesh.face_count()) * std::max(1u, iterations);
  Tessellator t(mesh, scope, budget);
  for (std::uint32_t i = 0; i < iterations && !t.out_of_budget(); ++i) (void)t.pass(true);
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
