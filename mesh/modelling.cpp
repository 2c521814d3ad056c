// Modelling operations: region selection by breadth-first search, drag with stored
// start positions, selection following topology events, sculpt, landscape raise,
// paint, and the event-reporting split/collapse clean-up of a drag step.
// Determinism: the search visits neighbours in the mesh's ccw fan order from a fixed
// start, results are sorted by id, all weights come from base::det::gaussian_falloff, and
// the visited set is only looked up, never iterated.
#include "mesh/modelling.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "base/det_math.h"
#include "mesh/id_set.h"
#include "mesh/operations.h"
#include "mesh/remesh.h"

namespace imc::mesh {
namespace {

// A tool's refusal of its arguments: "sculpt: amount_m must be finite, got inf".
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

float distance(glm::vec3 p, glm::vec3 c, DistanceMetric metric) {
  if (metric == DistanceMetric::horizontal) return glm::length(glm::vec2(p.x - c.x, p.z - c.z));
  return glm::length(p - c);
}

// Membership set of vertex ids for the breadth-first search: open addressing,
// grown by doubling; only looked up, never iterated (so its layout never matters).
class VisitedSet {
 public:
  VisitedSet() : slots_(256, kEmpty) {}
  // True when v was not in the set yet.
  bool insert(std::uint32_t v) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    if (!place(slots_, v)) return false;
    ++size_;
    return true;
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  static bool place(std::vector<std::uint32_t>& slots, std::uint32_t v) {
    const std::size_t mask = slots.size() - 1;
    for (std::size_t i = (v * 0x9E3779B1u) & mask;; i = (i + 1) & mask) {
      if (slots[i] == v) return false;
      if (slots[i] == kEmpty) {
        slots[i] = v;
        return true;
      }
    }
  }
  void grow() {
    std::vector<std::uint32_t> bigger(slots_.size() * 2, kEmpty);
    for (std::uint32_t v : slots_)
      if (v != kEmpty) place(bigger, v);
    slots_.swap(bigger);
  }
  std::vector<std::uint32_t> slots_;
  std::size_t size_ = 0;
};

base::Result<Selection> select(const Mesh& mesh, VertexId centre, float radius_m,
                               DistanceMetric metric, const char* who) {
  if (!mesh.is_live(centre))
    return bad_argument(who, "vertex " + std::to_string(centre.idx) + " is not live");
  if (!std::isfinite(radius_m) || !(radius_m > 0.0f))
    return bad_argument(who, "radius_m must be finite and > 0, got " + num(radius_m));
  const glm::vec3 c = mesh.position(centre);
  std::vector<std::pair<VertexId, float>> found{{centre, 0.0f}};
  VisitedSet seen;
  seen.insert(centre.idx);
  for (std::size_t i = 0; i < found.size(); ++i) {
    mesh.for_each_neighbor(found[i].first, [&](VertexId n) {
      if (!seen.insert(n.idx)) return;
      const float d = distance(mesh.position(n), c, metric);
      if (d < radius_m) found.emplace_back(n, d);
    });
  }
  std::sort(found.begin(), found.end());
  Selection s;
  s.vertices.reserve(found.size());
  s.distances.reserve(found.size());
  for (const auto& [v, d] : found) {
    s.vertices.push_back(v);
    s.distances.push_back(d);
  }
  return s;
}

// Index of v in the sorted selection, or npos.
std::size_t find(const DragSelection& s, VertexId v) {
  const auto it = std::lower_bound(s.vertices.begin(), s.vertices.end(), v);
  return it != s.vertices.end() && *it == v ? static_cast<std::size_t>(it - s.vertices.begin())
                                            : SIZE_MAX;
}

// Where the current step maps a vertex at p with distance d from: p - w(d) * D.
glm::vec3 rebased_start(const DragSelection& s, glm::vec3 p, float d) {
  return p - base::det::gaussian_falloff(d, s.radius_m) * s.displacement;
}

std::vector<VertexId> live_of(const Mesh& mesh, std::span<const VertexId> vs) {
  std::vector<VertexId> out;
  out.reserve(vs.size());
  for (VertexId v : vs)
    if (mesh.is_live(v)) out.push_back(v);
  return out;
}

std::uint32_t run_tessellation(Mesh& mesh, std::span<const VertexId> region,
                               const LocalTessellation& tessellate,
                               std::vector<VertexEvent>& events) {
  if (!tessellate || region.empty()) return 0;
  const std::vector<VertexId> live = live_of(mesh, region);
  tessellate(mesh, live, events);
  return static_cast<std::uint32_t>(events.size());
}

// Moves each selected vertex by w(d) * amount along a direction (per vertex).
template <class Direction>
base::Result<ToolStats> displace(Mesh& mesh, const Selection& s, float radius_m, float amount_m,
                                 Direction dir, const LocalTessellation& tessellate) {
  std::vector<glm::vec3> dirs(s.vertices.size());
  for (std::size_t i = 0; i < s.vertices.size(); ++i) dirs[i] = dir(s.vertices[i]);
  ToolStats st;
  st.selected = static_cast<std::uint32_t>(s.vertices.size());
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    const float w = base::det::gaussian_falloff(s.distances[i], radius_m);
    const glm::vec3 p = mesh.position(s.vertices[i]) + (w * amount_m) * dirs[i];
    if (p != mesh.position(s.vertices[i])) {
      mesh.set_position(s.vertices[i], p);
      ++st.moved;
    }
  }
  std::vector<VertexEvent> events;
  st.events = run_tessellation(mesh, s.vertices, tessellate, events);
  return st;
}

}  // namespace

base::Result<Selection> select_region(const Mesh& mesh, VertexId centre, float radius_m,
                                      DistanceMetric metric) {
  return select(mesh, centre, radius_m, metric, "select");
}

base::Result<DragSelection> select_for_drag(const Mesh& mesh, VertexId centre, float radius_m,
                                            DistanceMetric metric) {
  auto s = select(mesh, centre, radius_m, metric, "drag");
  if (!s) return s.error();
  DragSelection d;
  d.centre = centre;
  d.radius_m = radius_m;
  d.metric = metric;
  d.vertices = std::move(s->vertices);
  d.distances = std::move(s->distances);
  d.start.reserve(d.vertices.size());
  for (VertexId v : d.vertices) d.start.push_back(mesh.position(v));
  return d;
}

base::Result<ToolStats> drag_to(Mesh& mesh, DragSelection& selection, glm::vec3 displacement,
                                const LocalTessellation& tessellate) {
  if (!finite(displacement)) return bad_argument("drag", "displacement must be finite");
  selection.displacement = displacement;
  ToolStats st;
  st.selected = static_cast<std::uint32_t>(selection.vertices.size());
  for (std::size_t i = 0; i < selection.vertices.size(); ++i) {
    const VertexId v = selection.vertices[i];
    if (!mesh.is_live(v)) continue;
    const float w = base::det::gaussian_falloff(selection.distances[i], selection.radius_m);
    const glm::vec3 p = selection.start[i] + w * displacement;
    if (p != mesh.position(v)) {
      mesh.set_position(v, p);
      ++st.moved;
    }
  }
  std::vector<VertexEvent> events;
  st.events = run_tessellation(mesh, selection.vertices, tessellate, events);
  follow_topology(selection, mesh, events);
  return st;
}

base::Result<ToolStats> drag_landscape_to(Mesh& mesh, DragSelection& selection, float height_m,
                                          const LocalTessellation& tessellate) {
  if (!std::isfinite(height_m))
    return bad_argument("drag", "height_m must be finite, got " + num(height_m));
  return drag_to(mesh, selection, glm::vec3(0.0f, height_m, 0.0f), tessellate);
}

void follow_topology(DragSelection& s, const Mesh& mesh, std::span<const VertexEvent> events) {
  // Apply membership changes in order, remembering which entries need a new start.
  // Entries added, changed or erased by the replay live in an overlay (by vertex id)
  // over the sorted arrays, merged into them once at the end: the same result as
  // inserting and erasing in place, without shifting the arrays per event.
  struct Over {
    VertexId v;
    float d;
    glm::vec3 start;
    bool present;
  };
  std::vector<Over> over;
  IdMap at(events.size() + 4);
  struct Ref {
    float d = 0.0f;
    glm::vec3 start{0.0f};
    bool present = false;
  };
  auto get = [&](VertexId v) -> Ref {
    const std::uint32_t k = at.find(v.idx);
    if (k != IdMap::kAbsent) return {over[k].d, over[k].start, over[k].present};
    const std::size_t i = find(s, v);
    if (i == SIZE_MAX) return {};
    return {s.distances[i], s.start[i], true};
  };
  auto set = [&](VertexId v, float d, glm::vec3 start, bool present) {
    const std::uint32_t k = at.find(v.idx);
    if (k != IdMap::kAbsent) {
      over[k] = {v, d, start, present};
      return;
    }
    at.set(v.idx, static_cast<std::uint32_t>(over.size()));
    over.push_back({v, d, start, present});
  };
  std::vector<VertexId> rebase;
  for (const VertexEvent& e : events) {
    if (e.kind == VertexEvent::Kind::split) {
      const Ref ra = get(e.a), rb = get(e.b);
      if (!ra.present && !rb.present) continue;
      const float d = ra.present && rb.present ? 0.5f * (ra.d + rb.d) : ra.present ? ra.d : rb.d;
      set(e.vertex, d, rebased_start(s, mesh.position(e.vertex), d), true);  // start fixed below
      rebase.push_back(e.vertex);
    } else {
      const Ref rv = get(e.vertex);
      if (rv.present) set(e.vertex, rv.d, rv.start, false);
      Ref ra = get(e.a);
      if (!ra.present) continue;
      if (rv.present && rv.d == 0.0f) {  // the picked vertex's path lives on in a
        ra.d = 0.0f;
        ra.start = rv.start;
        set(e.a, ra.d, ra.start, true);
      }
      if (ra.d != 0.0f) rebase.push_back(e.a);
    }
  }
  for (VertexId v : rebase) {
    const Ref r = get(v);
    if (r.present && mesh.is_live(v) && r.d != 0.0f)
      set(v, r.d, rebased_start(s, mesh.position(v), r.d), true);
  }
  // Entries whose vertex died (also without an event: a foreign clean-up) drop out.
  if (over.empty()) {
    for (std::size_t i = s.vertices.size(); i-- > 0;) {
      if (mesh.is_live(s.vertices[i])) continue;
      const auto k = static_cast<std::ptrdiff_t>(i);
      s.vertices.erase(s.vertices.begin() + k);
      s.distances.erase(s.distances.begin() + k);
      s.start.erase(s.start.begin() + k);
    }
    return;
  }
  std::sort(over.begin(), over.end(), [](const Over& x, const Over& y) { return x.v < y.v; });
  DragSelection out;
  const std::size_t n = s.vertices.size() + over.size();
  out.vertices.reserve(n);
  out.distances.reserve(n);
  out.start.reserve(n);
  auto keep = [&](VertexId v, float d, glm::vec3 start) {
    if (!mesh.is_live(v)) return;
    out.vertices.push_back(v);
    out.distances.push_back(d);
    out.start.push_back(start);
  };
  std::size_t i = 0, j = 0;
  while (i < s.vertices.size() || j < over.size()) {
    if (j == over.size() || (i < s.vertices.size() && s.vertices[i] < over[j].v)) {
      keep(s.vertices[i], s.distances[i], s.start[i]);
      ++i;
      continue;
    }
    if (i < s.vertices.size() && s.vertices[i] == over[j].v) ++i;  // replaced or erased
    if (over[j].present) keep(over[j].v, over[j].d, over[j].start);
    ++j;
  }
  s.vertices = std::move(out.vertices);
  s.distances = std::move(out.distances);
  s.start = std::move(out.start);
}

base::Result<ToolStats> sculpt(Mesh& mesh, VertexId centre, float radius_m, float amount_m,
                               const LocalTessellation& tessellate) {
  if (!std::isfinite(amount_m))
    return bad_argument("sculpt", "amount_m must be finite, got " + num(amount_m));
  auto s = select(mesh, centre, radius_m, DistanceMetric::euclidean, "sculpt");
  if (!s) return s.error();
  return displace(
      mesh, *s, radius_m, amount_m, [&](VertexId v) { return vertex_normal(mesh, v); }, tessellate);
}

base::Result<ToolStats> raise_landscape(Mesh& mesh, VertexId centre, float radius_m, float amount_m,
                                        const LocalTessellation& tessellate) {
  if (!std::isfinite(amount_m))
    return bad_argument("landscape", "amount_m must be finite, got " + num(amount_m));
  auto s = select(mesh, centre, radius_m, DistanceMetric::horizontal, "landscape");
  if (!s) return s.error();
  return displace(
      mesh, *s, radius_m, amount_m, [](VertexId) { return glm::vec3(0.0f, 1.0f, 0.0f); },
      tessellate);
}

base::Result<ToolStats> paint(Mesh& mesh, VertexId centre, float radius_m, glm::vec4 rgba,
                              float strength) {
  if (!(strength >= 0.0f && strength <= 1.0f))
    return bad_argument("paint", "strength must be in [0, 1], got " + num(strength));
  if (!(std::isfinite(rgba.r) && std::isfinite(rgba.g) && std::isfinite(rgba.b) &&
        std::isfinite(rgba.a)))
    return bad_argument("paint", "rgba must be finite");
  auto s = select(mesh, centre, radius_m, DistanceMetric::euclidean, "paint");
  if (!s) return s.error();
  ToolStats st;
  st.selected = static_cast<std::uint32_t>(s->vertices.size());
  for (std::size_t i = 0; i < s->vertices.size(); ++i) {
    const VertexId v = s->vertices[i];
    const float w = strength * base::det::gaussian_falloff(s->distances[i], radius_m);
    const glm::vec4 old = mesh.color(v);
    const glm::vec4 c = glm::clamp(old + (rgba - old) * w, glm::vec4(0.0f), glm::vec4(1.0f));
    if (c != old) {
      mesh.set_color(v, c);
      ++st.moved;
    }
  }
  return st;
}

// ---- drag-step clean-up ------------------------------------------------------------
namespace {

HalfEdgeId edge_rep(const Mesh& m, HalfEdgeId h) {
  const HalfEdgeId mt = m.mate(h);
  return mt.is_valid() && mt < h ? mt : h;
}

float length2(const Mesh& m, HalfEdgeId h) {
  const glm::vec3 e = m.position(m.target(h)) - m.position(m.origin(h));
  return glm::dot(e, e);
}

// A candidate edge as one sortable key: the length's bits (a non-negative finite
// float orders like its bit pattern) above the half-edge id. Ascending keys give
// shortest first, ties by id; with the length bits inverted, longest first.
using Key = std::uint64_t;
Key short_key(float l2, HalfEdgeId h) {
  return (Key{std::bit_cast<std::uint32_t>(l2)} << 32) | h.idx;
}
Key long_key(float l2, HalfEdgeId h) {
  return (Key{~std::bit_cast<std::uint32_t>(l2)} << 32) | h.idx;
}
HalfEdgeId key_edge(Key k) {
  return HalfEdgeId(static_cast<std::uint32_t>(k));
}

// Edges outside the band around the live vertices of `scope` (ascending, no
// duplicates), one entry per edge (its smaller half-edge), long ones longest first,
// short ones shortest first, ties by id. An edge between two scope vertices is taken
// at the smaller id only (`in_scope` holds the scope), so nothing is seen twice.
// Cost: the scope's fans, with no sort of the edges that are in band.
void out_of_band(const Mesh& m, std::span<const VertexId> scope, const IdSet& in_scope, float lo2,
                 float hi2, std::vector<Key>& longs, std::vector<Key>& shorts) {
  longs.clear();
  shorts.clear();
  // The length from v's side: x - y is exactly -(y - x), so the squared length has
  // the same bits as length2(m, rep) without loading rep's own endpoints.
  auto consider = [&](HalfEdgeId h, glm::vec3 pv, VertexId w) {
    const glm::vec3 e = m.position(w) - pv;
    const float l2 = glm::dot(e, e);
    if (!(l2 > hi2) && !(l2 < lo2)) return;
    const HalfEdgeId rep = edge_rep(m, h);
    if (l2 > hi2)
      longs.push_back(long_key(l2, rep));
    else if (!m.is_border(rep) && !m.is_sharp(rep))
      shorts.push_back(short_key(l2, rep));
  };
  auto mine = [&](VertexId v, VertexId other) {
    return v.idx < other.idx || !in_scope.contains(other.idx);
  };
  for (const VertexId v : scope) {
    if (!m.is_live(v)) continue;
    const glm::vec3 pv = m.position(v);
    m.for_each_outgoing(v, [&](HalfEdgeId h) {
      const VertexId w = m.target(h);
      if (mine(v, w)) consider(h, pv, w);
      const HalfEdgeId in = m.prev(h);
      if (m.is_border(in)) {
        const VertexId u = m.origin(in);
        if (mine(v, u)) consider(in, pv, u);
      }
    });
  }
  std::sort(longs.begin(), longs.end());
  std::sort(shorts.begin(), shorts.end());
}

// can_collapse's too_long test on its own: true when collapsing `dir` to `p` would
// leave an edge at the merged vertex longer than sqrt(max2). can_collapse refuses
// every such collapse (with this or an earlier reason), so running this first gives
// the same decisions; it is several times cheaper (two fan walks, no lists), and in
// a stretched region most short edges fail it on every pass (measured: 9 in 10).
bool collapse_too_long(const Mesh& m, HalfEdgeId dir, glm::vec3 p, float max2) {
  const VertexId a = m.origin(dir), b = m.target(dir);
  auto far = [&](VertexId x) {
    if (x == a || x == b) return false;
    const glm::vec3 e = m.position(x) - p;
    return glm::dot(e, e) > max2;
  };
  // Mesh::for_each_neighbor's walk, stopping at the first far neighbour.
  auto any_far = [&](VertexId v) {
    const HalfEdgeId start = m.halfedge(v);
    if (!start.is_valid()) return false;
    HalfEdgeId h = start, last;
    for (std::uint32_t guard = 0; guard <= m.halfedge_slots(); ++guard) {
      if (far(m.target(h))) return true;
      last = h;
      h = m.vertex_ccw(h);
      if (!h.is_valid() || h == start) break;
    }
    return m.is_border(start) && far(m.origin(m.prev(last)));
  };
  return any_far(a) || any_far(b);
}

// Pass 0 looks at the whole region; every later pass only at the vertices the
// previous one created or merged into (their fans hold every edge that changed).
void split_collapse(Mesh& m, std::span<const VertexId> region, std::vector<VertexEvent>& events) {
  const TessellationParams& p = m.params();
  const float hi = p.split_ratio * p.edge_length, lo = p.collapse_ratio * p.edge_length;
  const float hi2 = hi * hi, lo2 = lo * lo;
  // A drag step may at most double its region's vertex count (and never exceeds the
  // mesh's cap), so a pathological step costs in proportion to the region.
  std::uint32_t budget =
      std::min<std::uint32_t>(p.max_operations, 2 * static_cast<std::uint32_t>(region.size()) + 16);
  std::vector<VertexId> scope(region.begin(), region.end()), touched;
  // The region comes from a DragSelection (ascending); sorted anyway, as the
  // "smaller id takes the edge" rule of out_of_band needs a duplicate-free scope.
  if (!std::is_sorted(scope.begin(), scope.end())) std::sort(scope.begin(), scope.end());
  scope.erase(std::unique(scope.begin(), scope.end()), scope.end());
  std::vector<Key> longs, shorts;
  IdSet in_scope;
  CollapseOptions opt;
  opt.max_edge_length = hi;
  const float max2 = opt.max_edge_length * opt.max_edge_length;  // as can_collapse computes it
  for (std::uint32_t pass = 0; pass < p.max_passes && budget > 0 && !scope.empty(); ++pass) {
    touched.clear();
    in_scope.reset(scope.size());
    for (VertexId v : scope) in_scope.insert(v.idx);
    out_of_band(m, scope, in_scope, lo2, hi2, longs, shorts);
    for (const Key k : longs) {
      if (budget == 0) break;
      const HalfEdgeId h = key_edge(k);
      if (!m.is_live(h) || length2(m, h) <= hi2) continue;
      const VertexId a = m.origin(h), b = m.target(h);
      const VertexId v = split_edge(m, h);
      events.push_back({VertexEvent::Kind::split, v, a, b});
      touched.push_back(v);
      --budget;
    }
    for (const Key k : shorts) {
      if (budget == 0) break;
      const HalfEdgeId h = key_edge(k);
      if (!m.is_live(h) || m.is_border(h) || m.is_sharp(h) || length2(m, h) >= lo2) continue;
      const VertexId a = m.origin(h), b = m.target(h);
      const bool fa = is_feature(m, a), fb = is_feature(m, b);
      if (fa && fb) continue;
      // Features stay put; otherwise the smaller id survives at the midpoint.
      const HalfEdgeId dir = fa ? m.mate(h) : fb ? h : (a < b ? m.mate(h) : h);
      const glm::vec3 pos = fa   ? m.position(a)
                            : fb ? m.position(b)
                                 : (m.position(a) + m.position(b)) * 0.5f;
      if (collapse_too_long(m, dir, pos, max2)) continue;
      if (can_collapse(m, dir, pos, opt) != OpStatus::ok) continue;
      const VertexId removed = m.origin(dir), kept = m.target(dir);
      if (collapse_edge(m, dir, pos, opt) != OpStatus::ok) continue;
      events.push_back({VertexEvent::Kind::collapse, removed, kept, VertexId()});
      touched.push_back(kept);
      --budget;
    }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    scope.swap(touched);
  }
}

}  // namespace

LocalTessellation drag_step_cleanup() {
  return [](Mesh& mesh, std::span<const VertexId> region, std::vector<VertexEvent>& events) {
    split_collapse(mesh, region, events);
  };
}

LocalTessellation region_tessellation() {
  return [](Mesh& mesh, std::span<const VertexId> region, std::vector<VertexEvent>& events) {
    std::vector<TessellationEvent> done;
    (void)tessellate(mesh, region, &done);
    for (const TessellationEvent& e : done)
      events.push_back({e.kind == TessellationEvent::Kind::split ? VertexEvent::Kind::split
                                                                 : VertexEvent::Kind::collapse,
                        e.vertex, e.a, e.b});
  };
}

}  // namespace imc::mesh
