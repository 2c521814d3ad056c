// Structural invariants of the half-edge mesh (see validate.h).
#include "mesh/validate.h"

#include <algorithm>
#include <cstdint>

namespace imc::mesh {

namespace {

class Reporter {
 public:
  Reporter(ValidationReport& r, std::size_t max) : r_(r), max_(max) {}
  void add(std::string msg) {
    ++r_.total;
    if (r_.violations.size() < max_) r_.violations.push_back(std::move(msg));
  }

 private:
  ValidationReport& r_;
  std::size_t max_;
};

std::string n(std::uint32_t i) {
  return i == 0xFFFFFFFFu ? std::string("invalid") : std::to_string(i);
}

template <class IdT, class Records>
void check_free_list(Reporter& rep, const char* what, std::span<const IdT> list,
                     const Records& recs) {
  std::vector<std::uint8_t> seen(recs.size(), 0);
  std::size_t deleted = 0;
  for (const auto& r : recs) deleted += r.deleted ? 1 : 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const IdT id = list[i];
    const std::string where = std::string(what) + " free list[" + std::to_string(i) + "]";
    if (id.idx >= recs.size()) {
      rep.add(where + ": id " + n(id.idx) + " out of range");
      continue;
    }
    if (!recs[id.idx].deleted) rep.add(where + ": " + what + " " + n(id.idx) + " is not deleted");
    if (seen[id.idx]) rep.add(where + ": " + what + " " + n(id.idx) + " listed twice");
    seen[id.idx] = 1;
  }
  if (deleted != list.size()) {
    rep.add(std::string(what) + " free list holds " + std::to_string(list.size()) + " ids but " +
            std::to_string(deleted) + " slots are deleted");
  }
}

}  // namespace

std::string ValidationReport::text() const {
  if (ok()) return "ok";
  std::string out;
  for (const std::string& v : violations) out += v + "\n";
  if (total > violations.size())
    out += "... and " + std::to_string(total - violations.size()) + " more\n";
  return out;
}

ValidationReport validate(const Mesh& m, const ValidateOptions& options) {
  ValidationReport report;
  Reporter rep(report, options.max_messages);
  const auto vrec = m.vertex_records();
  const auto hrec = m.halfedge_records();
  const auto frec = m.face_records();

  check_free_list(rep, "vertex", m.free_vertices(), vrec);
  check_free_list(rep, "half-edge", m.free_halfedges(), hrec);
  check_free_list(rep, "face", m.free_faces(), frec);

  auto live_h = [&](HalfEdgeId h) { return m.is_live(h); };

  // Deleted slots hold canonical defaults (so equal states have equal bytes).
  for (std::uint32_t i = 0; i < vrec.size(); ++i) {
    const auto& r = vrec[i];
    if (r.deleted && (r.out.is_valid() || r.position != glm::vec3(0.0f) ||
                      r.uv != glm::vec2(0.0f) || r.color != Mesh::kDefaultColor)) {
      rep.add("vertex " + n(i) + ": deleted slot is not reset");
    }
  }
  for (std::uint32_t i = 0; i < hrec.size(); ++i) {
    const auto& r = hrec[i];
    if (r.deleted && (r.origin.is_valid() || r.next.is_valid() || r.prev.is_valid() ||
                      r.mate.is_valid() || r.face.is_valid() || r.sharp)) {
      rep.add("half-edge " + n(i) + ": deleted slot is not reset");
    }
  }
  for (std::uint32_t i = 0; i < frec.size(); ++i) {
    if (frec[i].deleted && frec[i].halfedge.is_valid())
      rep.add("face " + n(i) + ": deleted slot is not reset");
  }

  // Half-edges: rings of three, mates, origins, faces.
  std::vector<std::uint32_t> out_count(vrec.size(), 0);
  for (std::uint32_t i = 0; i < hrec.size(); ++i) {
    const auto& r = hrec[i];
    if (r.deleted) continue;
    const std::string where = "half-edge " + n(i) + ": ";
    const HalfEdgeId h(i);
    if (!m.is_live(r.origin)) {
      rep.add(where + "origin " + n(r.origin.idx) + " is not a live vertex");
    } else {
      ++out_count[r.origin.idx];
    }
    if (!live_h(r.next) || !live_h(r.prev)) {
      rep.add(where + "next " + n(r.next.idx) + " / prev " + n(r.prev.idx) + " not live");
      continue;
    }
    if (m.prev(r.next) != h)
      rep.add(where + "prev(next) is " + n(m.prev(r.next).idx) + ", expected " + n(i));
    if (m.next(r.prev) != h)
      rep.add(where + "next(prev) is " + n(m.next(r.prev).idx) + ", expected " + n(i));
    if (live_h(m.next(r.next)) && m.next(m.next(r.next)) != h)
      rep.add(where + "face ring is not of length 3");
    if (!m.is_live(r.face)) {
      rep.add(where + "face " + n(r.face.idx) + " is not live");
    } else {
      if (m.face(r.next) != r.face) rep.add(where + "next lies in another face");
      const auto fh = m.face_halfedges(r.face);
      if (std::find(fh.begin(), fh.end(), h) == fh.end()) {
        rep.add(where + "not in the ring of its face " + n(r.face.idx));
      }
    }
    if (r.mate.is_valid()) {
      if (!live_h(r.mate)) {
        rep.add(where + "mate " + n(r.mate.idx) + " is not live");
      } else {
        if (m.mate(r.mate) != h)
          rep.add(where + "mate(mate) is " + n(m.mate(r.mate).idx) + ", expected " + n(i));
        if (m.origin(r.mate) != m.target(h))
          rep.add(where + "mate does not start at this half-edge's target");
        if (m.face(r.mate) == r.face) rep.add(where + "mate lies in the same face");
        if (m.is_sharp(r.mate) != r.sharp) rep.add(where + "sharp flag differs from its mate's");
      }
    }
  }

  std::uint32_t sharp = 0;
  for (const auto& r : hrec) sharp += (r.sharp && !r.deleted) ? 1 : 0;
  if (sharp != m.sharp_halfedge_count()) {
    rep.add("sharp half-edge count is " + std::to_string(m.sharp_halfedge_count()) + ", counted " +
            std::to_string(sharp));
  }

  // Faces.
  for (std::uint32_t i = 0; i < frec.size(); ++i) {
    if (frec[i].deleted) continue;
    const FaceId f(i);
    const HalfEdgeId h = frec[i].halfedge;
    if (!live_h(h)) {
      rep.add("face " + n(i) + ": half-edge " + n(h.idx) + " is not live");
      continue;
    }
    if (m.face(h) != f)
      rep.add("face " + n(i) + ": its half-edge " + n(h.idx) + " names face " + n(m.face(h).idx));
  }
  if (report.total > 0) return report;  // fan walks below need sound rings

  // Vertices: outgoing half-edge, border preference, one manifold fan, no multi-edges.
  for (std::uint32_t i = 0; i < vrec.size(); ++i) {
    const auto& r = vrec[i];
    if (r.deleted) continue;
    const VertexId v(i);
    const std::string where = "vertex " + n(i) + ": ";
    if (!r.out.is_valid()) {
      if (out_count[i] > 0)
        rep.add(where + "has faces but no outgoing half-edge");
      else if (!options.allow_isolated_vertices)
        rep.add(where + "is isolated (no faces)");
      continue;
    }
    if (!live_h(r.out) || m.origin(r.out) != v) {
      rep.add(where + "outgoing half-edge " + n(r.out.idx) + " does not start here");
      continue;
    }
    std::uint32_t fan = 0;
    bool open_end = false;
    std::vector<VertexId> nbrs;
    m.for_each_outgoing(v, [&](HalfEdgeId h) {
      ++fan;
      open_end = !m.vertex_ccw(h).is_valid();
      nbrs.push_back(m.target(h));
    });
    if (open_end && !m.is_border(r.out)) {
      rep.add(where + "on a border but its outgoing half-edge is not the border one");
      continue;
    }
    if (fan != out_count[i]) {
      rep.add(where + "non-manifold: " + std::to_string(out_count[i]) + " outgoing half-edges, " +
              std::to_string(fan) + " in the fan of its outgoing half-edge");
    }
    if (m.is_border(r.out)) nbrs.push_back(m.origin(m.prev(m.outgoing_halfedges(v).back())));
    std::sort(nbrs.begin(), nbrs.end());
    if (std::adjacent_find(nbrs.begin(), nbrs.end()) != nbrs.end()) {
      rep.add(where + "two edges lead to the same neighbour");
    }
  }
  return report;
}

}  // namespace imc::mesh
