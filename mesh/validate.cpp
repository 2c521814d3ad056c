// Structural invariants of the half-edge mesh (see validate.h): the one implementation,
// shared by validate() and deserialize().
#include "mesh/validate.h"

#include <algorithm>
#include <cstdint>

namespace imc::mesh {

namespace {

std::string n(std::uint32_t i) {
  return i == 0xFFFFFFFFu ? std::string("invalid") : std::to_string(i);
}

using VRec = Mesh::VertexRec;
using HRec = Mesh::HalfEdgeRec;
using FRec = Mesh::FaceRec;

// The checks in their report order. Every id is bounds-checked before it is followed,
// so any arrays are safe. A message is built only when the report keeps it; with
// stop_at_first every pass ends at the first violation.
class StructureCheck {
 public:
  StructureCheck(const MeshRecords& r, const ValidateOptions& o, ValidationReport& report)
      : r_(r),
        o_(o),
        report_(report),
        nv_(static_cast<std::uint32_t>(r.vertices.size())),
        nh_(static_cast<std::uint32_t>(r.halfedges.size())),
        nf_(static_cast<std::uint32_t>(r.faces.size())) {}

  void run() {
    free_list("vertex", r_.free_vertices, r_.vertices);
    free_list("half-edge", r_.free_halfedges, r_.halfedges);
    free_list("face", r_.free_faces, r_.faces);
    deleted_slots();
    halfedges();
    sharp_count();
    faces();
    if (report_.total > 0) return;  // the fan walks below need sound rings
    vertices();
  }

 private:
  // Records one violation; `text` is called only when the report keeps the message.
  template <class F>
  void add(F&& text) {
    if (done()) return;
    ++report_.total;
    if (report_.violations.size() < o_.max_messages) report_.violations.push_back(text());
  }
  bool done() const { return o_.stop_at_first && report_.total > 0; }

  bool live_v(VertexId v) const { return v.idx < nv_ && !r_.vertices[v.idx].deleted; }
  bool live_h(HalfEdgeId h) const { return h.idx < nh_ && !r_.halfedges[h.idx].deleted; }
  bool live_f(FaceId f) const { return f.idx < nf_ && !r_.faces[f.idx].deleted; }
  const HRec& he(HalfEdgeId h) const { return r_.halfedges[h.idx]; }  // live_h(h) checked

  template <class IdT, class Rec>
  void free_list(const char* what, std::span<const IdT> list, std::span<const Rec> recs) {
    seen_.assign(recs.size(), 0);
    std::size_t deleted = 0;
    for (const Rec& rec : recs) deleted += rec.deleted ? 1 : 0;
    for (std::size_t i = 0; i < list.size() && !done(); ++i) {
      const std::uint32_t id = list[i].idx;
      auto where = [&] { return std::string(what) + " free list[" + std::to_string(i) + "]: "; };
      if (id >= recs.size()) {
        add([&] { return where() + "id " + n(id) + " out of range"; });
        continue;
      }
      if (!recs[id].deleted) add([&] { return where() + what + " " + n(id) + " is not deleted"; });
      if (seen_[id]) add([&] { return where() + what + " " + n(id) + " listed twice"; });
      seen_[id] = 1;
    }
    if (deleted != list.size()) {
      add([&] {
        return std::string(what) + " free list holds " + std::to_string(list.size()) + " ids but " +
               std::to_string(deleted) + " slots are deleted";
      });
    }
  }

  // Deleted slots hold canonical defaults (so equal states have equal bytes).
  void deleted_slots() {
    for (std::uint32_t i = 0; i < nv_ && !done(); ++i) {
      const VRec& v = r_.vertices[i];
      if (v.deleted && (v.out.is_valid() || v.position != glm::vec3(0.0f) ||
                        v.uv != glm::vec2(0.0f) || v.color != Mesh::kDefaultColor)) {
        add([&] { return "vertex " + n(i) + ": deleted slot is not reset"; });
      }
    }
    for (std::uint32_t i = 0; i < nh_ && !done(); ++i) {
      const HRec& h = r_.halfedges[i];
      if (h.deleted && (h.origin.is_valid() || h.next.is_valid() || h.prev.is_valid() ||
                        h.mate.is_valid() || h.face.is_valid() || h.sharp)) {
        add([&] { return "half-edge " + n(i) + ": deleted slot is not reset"; });
      }
    }
    for (std::uint32_t i = 0; i < nf_ && !done(); ++i) {
      if (r_.faces[i].deleted && r_.faces[i].halfedge.is_valid())
        add([&] { return "face " + n(i) + ": deleted slot is not reset"; });
    }
  }

  // Half-edges: rings of three, mates, origins, faces; counts outgoing half-edges.
  void halfedges() {
    out_count_.assign(nv_, 0);
    for (std::uint32_t i = 0; i < nh_ && !done(); ++i) {
      const HRec& r = r_.halfedges[i];
      if (r.deleted) continue;
      auto where = [i] { return "half-edge " + n(i) + ": "; };
      if (!live_v(r.origin)) {
        add([&] { return where() + "origin " + n(r.origin.idx) + " is not a live vertex"; });
      } else {
        ++out_count_[r.origin.idx];
      }
      if (!live_h(r.next) || !live_h(r.prev)) {
        add([&] {
          return where() + "next " + n(r.next.idx) + " / prev " + n(r.prev.idx) + " not live";
        });
        continue;
      }
      const HRec& nx = he(r.next);
      const HRec& pv = he(r.prev);
      if (nx.prev.idx != i)
        add([&] { return where() + "prev(next) is " + n(nx.prev.idx) + ", expected " + n(i); });
      if (pv.next.idx != i)
        add([&] { return where() + "next(prev) is " + n(pv.next.idx) + ", expected " + n(i); });
      if (live_h(nx.next) && he(nx.next).next.idx != i)
        add([&] { return where() + "face ring is not of length 3"; });
      if (!live_f(r.face)) {
        add([&] { return where() + "face " + n(r.face.idx) + " is not live"; });
      } else {
        if (nx.face != r.face) add([&] { return where() + "next lies in another face"; });
        if (!in_ring_of(HalfEdgeId(i), r_.faces[r.face.idx].halfedge))
          add([&] { return where() + "not in the ring of its face " + n(r.face.idx); });
      }
      if (r.mate.is_valid()) mate(i, r, nx);
    }
  }
  // Whether h is one of the face's half-edges h0, next(h0), prev(h0).
  bool in_ring_of(HalfEdgeId h, HalfEdgeId h0) const {
    return h0 == h || (h0.idx < nh_ && (he(h0).next == h || he(h0).prev == h));
  }
  void mate(std::uint32_t i, const HRec& r, const HRec& nx) {
    auto where = [i] { return "half-edge " + n(i) + ": "; };
    if (!live_h(r.mate)) {
      add([&] { return where() + "mate " + n(r.mate.idx) + " is not live"; });
      return;
    }
    const HRec& mt = he(r.mate);
    if (mt.mate.idx != i)
      add([&] { return where() + "mate(mate) is " + n(mt.mate.idx) + ", expected " + n(i); });
    if (mt.origin != nx.origin)
      add([&] { return where() + "mate does not start at this half-edge's target"; });
    if (mt.face == r.face) add([&] { return where() + "mate lies in the same face"; });
    if (mt.sharp != r.sharp) add([&] { return where() + "sharp flag differs from its mate's"; });
  }

  void sharp_count() {
    if (!r_.sharp_halfedges) return;
    std::uint32_t sharp = 0;
    for (const HRec& h : r_.halfedges) sharp += (h.sharp && !h.deleted) ? 1 : 0;
    if (sharp != *r_.sharp_halfedges) {
      add([&] {
        return "sharp half-edge count is " + std::to_string(*r_.sharp_halfedges) + ", counted " +
               std::to_string(sharp);
      });
    }
  }

  void faces() {
    for (std::uint32_t i = 0; i < nf_ && !done(); ++i) {
      if (r_.faces[i].deleted) continue;
      const HalfEdgeId h = r_.faces[i].halfedge;
      if (!live_h(h)) {
        add([&] { return "face " + n(i) + ": half-edge " + n(h.idx) + " is not live"; });
        continue;
      }
      if (he(h).face.idx != i) {
        add([&] {
          return "face " + n(i) + ": its half-edge " + n(h.idx) + " names face " +
                 n(he(h).face.idx);
        });
      }
    }
  }

  // Vertices: outgoing half-edge, border preference, one manifold fan, no multi-edges.
  // Runs only on sound rings (every live half-edge has live next/prev and a live or no
  // mate), so the fan walk stays in range; the guard bounds it on any input.
  void vertices() {
    std::vector<std::uint32_t> nbrs;
    for (std::uint32_t i = 0; i < nv_ && !done(); ++i) {
      const VRec& r = r_.vertices[i];
      if (r.deleted) continue;
      auto where = [i] { return "vertex " + n(i) + ": "; };
      if (!r.out.is_valid()) {
        if (out_count_[i] > 0)
          add([&] { return where() + "has faces but no outgoing half-edge"; });
        else if (!o_.allow_isolated_vertices)
          add([&] { return where() + "is isolated (no faces)"; });
        continue;
      }
      if (!live_h(r.out) || he(r.out).origin.idx != i) {
        add([&] {
          return where() + "outgoing half-edge " + n(r.out.idx) + " does not start here";
        });
        continue;
      }
      std::uint32_t fan = 0;
      bool open_end = false;
      nbrs.clear();
      HalfEdgeId h = r.out, last;
      for (std::uint32_t guard = 0; guard <= nh_; ++guard) {
        ++fan;
        last = h;
        const HalfEdgeId ccw = he(he(h).prev).mate;  // vertex_ccw
        open_end = !ccw.is_valid();
        nbrs.push_back(he(he(h).next).origin.idx);  // target
        h = ccw;
        if (!h.is_valid() || h == r.out) break;
      }
      const bool border_out = !he(r.out).mate.is_valid();
      if (open_end && !border_out) {
        add([&] {
          return where() + "on a border but its outgoing half-edge is not the border one";
        });
        continue;
      }
      if (fan != out_count_[i]) {
        add([&] {
          return where() + "non-manifold: " + std::to_string(out_count_[i]) +
                 " outgoing half-edges, " + std::to_string(fan) +
                 " in the fan of its outgoing half-edge";
        });
      }
      if (border_out) nbrs.push_back(he(he(last).prev).origin.idx);
      std::sort(nbrs.begin(), nbrs.end());
      if (std::adjacent_find(nbrs.begin(), nbrs.end()) != nbrs.end())
        add([&] { return where() + "two edges lead to the same neighbour"; });
    }
  }

  const MeshRecords& r_;
  const ValidateOptions& o_;
  ValidationReport& report_;
  std::uint32_t nv_, nh_, nf_;
  std::vector<std::uint8_t> seen_;
  std::vector<std::uint32_t> out_count_;
};

}  // namespace

std::string ValidationReport::text() const {
  if (ok()) return "ok";
  std::string out;
  for (const std::string& v : violations) out += v + "\n";
  if (total > violations.size())
    out += "... and " + std::to_string(total - violations.size()) + " more\n";
  return out;
}

ValidationReport validate_records(const MeshRecords& records, const ValidateOptions& options) {
  ValidationReport report;
  StructureCheck(records, options, report).run();
  return report;
}

ValidationReport validate(const Mesh& m, const ValidateOptions& options) {
  return validate_records(
      {m.vertex_records(), m.halfedge_records(), m.face_records(), m.free_vertices(),
       m.free_halfedges(), m.free_faces(), m.sharp_halfedge_count()},
      options);
}

}  // namespace imc::mesh
