// Pipe editing (see pipe_edit.h): find the tube's rings from its end rings, remove
// faces and vertices in ring order, cap the rings that become ends, move ring
// vertices radially. Every removal collects its faces first, detaches the surviving
// neighbours (their half-edges become border), deletes, then fixes the outgoing
// half-edge of each vertex that got a border, so the mesh is valid between steps.
#include "mesh/pipe_edit.h"

#include <charconv>
#include <cmath>
#include <string>

#include "mesh/pipes_detail.h"

namespace imc::mesh {
namespace {

using pipe_detail::add_cap;
using pipe_detail::intact_cap;

base::Error refuse(std::string who, std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, std::move(who), {}, std::move(why)};
}

std::string who(std::uint32_t pipe) {
  return "pipe " + std::to_string(pipe);
}

std::string num(float x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// The pipe, or why there is none to edit.
base::Result<const Pipe*> find(const PipeSet& set, std::uint32_t pipe) {
  if (pipe >= set.pipes.size())
    return refuse("pipe edit", "no pipe " + std::to_string(pipe) + " (" +
                                   std::to_string(set.pipes.size()) + " pipes)");
  const Pipe& p = set.pipes[pipe];
  if (p.centreline.empty()) return refuse(who(pipe), "deleted");
  return &p;
}

base::Error broken(std::uint32_t pipe, std::size_t ring) {
  return refuse(who(pipe),
                "its mesh is no longer an intact tube (ring " + std::to_string(ring) + ")");
}

// Ring b after ring a: b_j+1 is the third vertex of face (a_j, a_j+1, b_j+1), and
// face (a_j, b_j+1, b_j) closes the strip. Empty when the mesh is not that strip.
std::vector<VertexId> next_ring(const Mesh& mesh, const std::vector<VertexId>& a) {
  const std::size_t n = a.size();
  std::vector<VertexId> b(n);
  for (std::size_t j = 0; j < n; ++j) {
    const HalfEdgeId h = mesh.find_halfedge(a[j], a[(j + 1) % n]);
    if (!h.is_valid() || mesh.is_border(h)) return {};
    b[(j + 1) % n] = mesh.target(mesh.next(h));
  }
  for (std::size_t j = 0; j < n; ++j) {
    const HalfEdgeId h = mesh.find_halfedge(a[j], b[(j + 1) % n]);
    if (!h.is_valid() || mesh.target(mesh.next(h)) != b[j]) return {};
  }
  return b;
}

// The faces of the strip between ring a and the next ring b, in ring order.
void strip_faces(const Mesh& mesh, const std::vector<VertexId>& a, const std::vector<VertexId>& b,
                 std::vector<FaceId>& out) {
  const std::size_t n = a.size();
  for (std::size_t j = 0; j < n; ++j) {
    out.push_back(mesh.face(mesh.find_halfedge(a[j], a[(j + 1) % n])));
    out.push_back(mesh.face(mesh.find_halfedge(a[j], b[(j + 1) % n])));
  }
}

void cap_faces(const Mesh& mesh, const std::vector<VertexId>& ring, PipeSide side,
               std::vector<FaceId>& out) {
  const std::size_t n = ring.size();
  for (std::size_t j = 0; j < n; ++j) {
    const VertexId p = ring[j], q = ring[(j + 1) % n];
    out.push_back(
        mesh.face(side == PipeSide::front ? mesh.find_halfedge(q, p) : mesh.find_halfedge(p, q)));
  }
}

// Deletes `faces` and `vertices` (every face of a deleted vertex must be in `faces`).
void remove_elements(Mesh& mesh, const std::vector<FaceId>& faces,
                     const std::vector<VertexId>& vertices) {
  std::vector<std::uint8_t> gone(mesh.face_slots(), 0);
  for (FaceId f : faces) gone[f.idx] = 1;
  std::vector<HalfEdgeId> opened;  // surviving half-edges that become border
  for (FaceId f : faces) {
    for (HalfEdgeId h : mesh.face_halfedges(f)) {
      const HalfEdgeId m = mesh.mate(h);
      if (m.is_valid() && gone[mesh.face(m).idx] == 0) {
        mesh.set_mate(m, HalfEdgeId());
        opened.push_back(m);
      }
    }
  }
  for (FaceId f : faces) {
    for (HalfEdgeId h : mesh.face_halfedges(f)) mesh.delete_halfedge(h);
    mesh.delete_face(f);
  }
  for (VertexId v : vertices) mesh.delete_vertex(v);
  for (HalfEdgeId m : opened) mesh.adjust_outgoing(mesh.origin(m), m);
}

// The frame vector of an existing ring around c (tangent t): its first vertex's
// direction from c, made perpendicular to t.
glm::vec3 frame_of(const Mesh& mesh, const std::vector<VertexId>& ring, glm::vec3 c, glm::vec3 t) {
  const glm::vec3 d = mesh.position(ring[0]) - c;
  const float len = glm::length(d);
  return pipe_detail::transport(len > 0.0f ? d / len : pipe_detail::any_perpendicular(t), t);
}

glm::vec3 unit(glm::vec3 d) {
  const float len = glm::length(d);
  return len > 0.0f ? d / len : glm::vec3(1.0f, 0.0f, 0.0f);
}

// The end at `side` becomes ring `ring` (index into the pipe's present centreline),
// capped; t points away from the pipe's interior at the back, into it at the front.
base::Status cap_end(Pipe& pipe, Mesh& mesh, const std::vector<VertexId>& ring, PipeSide side) {
  const std::size_t n = pipe.centreline.size();
  const glm::vec3 c = side == PipeSide::front ? pipe.centreline[0] : pipe.centreline[n - 1];
  const glm::vec3 t = side == PipeSide::front
                          ? unit(pipe.centreline[1] - pipe.centreline[0])
                          : unit(pipe.centreline[n - 1] - pipe.centreline[n - 2]);
  auto cap = add_cap(mesh, pipe, ring, c, side);
  if (!cap) return std::move(cap).error();
  (side == PipeSide::front ? pipe.front : pipe.back) = PipeEnd{ring, frame_of(mesh, ring, c, t)};
  return base::Ok{};
}

}  // namespace

std::uint32_t segment_count(const Pipe& pipe) {
  return pipe.centreline.size() < 2 ? 0u : static_cast<std::uint32_t>(pipe.centreline.size() - 1);
}

base::Result<PipeRings> pipe_rings(const PipeSet& set, const Mesh& mesh, std::uint32_t pipe) {
  auto found = find(set, pipe);
  if (!found) return std::move(found).error();
  const Pipe& p = *found.value();
  if (segment_count(p) == 0) return refuse(who(pipe), "has no segments");
  const std::size_t last = p.centreline.size() - 1;
  PipeRings out;
  out.front_cap = intact_cap(mesh, p.front, PipeSide::front);
  if (!out.front_cap.is_valid() || p.front.ring.size() != p.sides) return broken(pipe, 0);
  out.back_cap = intact_cap(mesh, p.back, PipeSide::back);
  if (!out.back_cap.is_valid() || p.back.ring.size() != p.sides) return broken(pipe, last);
  out.rings.reserve(p.centreline.size());
  out.rings.push_back(p.front.ring);
  for (std::size_t i = 1; i <= last; ++i) {
    std::vector<VertexId> b = next_ring(mesh, out.rings.back());
    if (b.empty()) return broken(pipe, i);
    out.rings.push_back(std::move(b));
  }
  if (out.rings.back() != p.back.ring) return broken(pipe, last);
  return out;
}

base::Status delete_pipe(PipeSet& set, Mesh& mesh, std::uint32_t pipe) {
  auto found = find(set, pipe);
  if (!found) return std::move(found).error();
  if (segment_count(*found.value()) > 0) {
    auto rings = pipe_rings(set, mesh, pipe);
    if (!rings) return std::move(rings).error();
    const PipeRings& r = rings.value();
    std::vector<FaceId> faces;
    std::vector<VertexId> vertices;
    cap_faces(mesh, r.rings.front(), PipeSide::front, faces);
    for (std::size_t i = 0; i + 1 < r.rings.size(); ++i)
      strip_faces(mesh, r.rings[i], r.rings[i + 1], faces);
    cap_faces(mesh, r.rings.back(), PipeSide::back, faces);
    vertices.push_back(r.front_cap);
    for (const std::vector<VertexId>& ring : r.rings)
      vertices.insert(vertices.end(), ring.begin(), ring.end());
    vertices.push_back(r.back_cap);
    remove_elements(mesh, faces, vertices);
  }
  set.pipes[pipe] = Pipe{};
  return base::Ok{};
}

base::Result<std::uint32_t> cut_pipe(PipeSet& set, Mesh& mesh, std::uint32_t pipe,
                                     std::uint32_t segment) {
  auto rings = pipe_rings(set, mesh, pipe);
  if (!rings) return std::move(rings).error();
  const std::uint32_t segments = segment_count(set.pipes[pipe]);
  if (segments < 3)
    return refuse(who(pipe),
                  "too short to cut (" + std::to_string(segments) + " segments, a cut needs 3)");
  if (segment < 1 || segment > segments - 2)
    return refuse(who(pipe), "cut segment must be in 1.." + std::to_string(segments - 2) +
                                 ", got " + std::to_string(segment));
  if (set.pipes.size() >= (1u << 16)) return refuse(who(pipe), "no room for another pipe");
  const std::vector<std::vector<VertexId>>& r = rings.value().rings;
  std::vector<FaceId> faces;
  strip_faces(mesh, r[segment], r[segment + 1], faces);
  remove_elements(mesh, faces, {});
  Pipe& a = set.pipes[pipe];
  Pipe b;
  b.centreline.assign(a.centreline.begin() + segment + 1, a.centreline.end());
  b.radius_m = a.radius_m;
  b.color = a.color;
  b.sides = a.sides;
  b.front_index = a.front_index + static_cast<std::int32_t>(segment) + 1;
  b.back = a.back;
  a.centreline.resize(segment + 1);
  if (auto s = cap_end(a, mesh, r[segment], PipeSide::back); !s) return std::move(s).error();
  if (auto s = cap_end(b, mesh, r[segment + 1], PipeSide::front); !s) return std::move(s).error();
  set.pipes.push_back(std::move(b));
  return static_cast<std::uint32_t>(set.pipes.size() - 1);
}

base::Status shorten_pipe(PipeSet& set, Mesh& mesh, std::uint32_t pipe, PipeSide side,
                          std::uint32_t count) {
  auto rings = pipe_rings(set, mesh, pipe);
  if (!rings) return std::move(rings).error();
  const std::uint32_t segments = segment_count(set.pipes[pipe]);
  if (count < 1 || count > segments - 1)
    return refuse(who(pipe), "shorten count must be in 1.." + std::to_string(segments - 1) +
                                 ", got " + std::to_string(count));
  const PipeRings& pr = rings.value();
  const std::vector<std::vector<VertexId>>& r = pr.rings;
  const std::size_t last = r.size() - 1;
  std::vector<FaceId> faces;
  std::vector<VertexId> vertices;
  const bool back = side == PipeSide::back;
  cap_faces(mesh, back ? r[last] : r[0], side, faces);
  vertices.push_back(back ? pr.back_cap : pr.front_cap);
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::size_t outer = back ? last - k : k;  // the ring that goes
    const std::size_t lo = back ? outer - 1 : outer;
    strip_faces(mesh, r[lo], r[lo + 1], faces);
    vertices.insert(vertices.end(), r[outer].begin(), r[outer].end());
  }
  remove_elements(mesh, faces, vertices);
  Pipe& p = set.pipes[pipe];
  if (back) {
    p.centreline.resize(p.centreline.size() - count);
  } else {
    p.centreline.erase(p.centreline.begin(), p.centreline.begin() + count);
    p.front_index += static_cast<std::int32_t>(count);
  }
  return cap_end(p, mesh, back ? r[last - count] : r[count], side);
}

base::Status set_pipe_radius(PipeSet& set, Mesh& mesh, std::uint32_t pipe, std::uint32_t first,
                             std::uint32_t last, float radius_m) {
  if (!(radius_m > 0.0f && radius_m <= kMaxPipeRadiusM))
    return refuse("pipe edit",
                  "radius_m must be in (0, " + num(kMaxPipeRadiusM) + "], got " + num(radius_m));
  auto rings = pipe_rings(set, mesh, pipe);
  if (!rings) return std::move(rings).error();
  Pipe& p = set.pipes[pipe];
  const std::uint32_t segments = segment_count(p);
  if (first > last || last > segments)
    return refuse(who(pipe), "rings must satisfy first <= last <= " + std::to_string(segments) +
                                 ", got " + std::to_string(first) + ".." + std::to_string(last));
  for (std::uint32_t i = first; i <= last; ++i) {
    const glm::vec3 c = p.centreline[i];
    for (VertexId v : rings.value().rings[i]) {
      const glm::vec3 d = mesh.position(v) - c;
      const float len = glm::length(d);
      if (len > 0.0f) mesh.set_position(v, c + d * (radius_m / len));
    }
  }
  if (first == 0 && last == segments) p.radius_m = radius_m;
  return base::Ok{};
}

std::optional<PipeSegmentRef> nearest_segment(const PipeSet& set, glm::vec3 point,
                                              float threshold_m) {
  std::optional<PipeSegmentRef> best;
  for (std::uint32_t i = 0; i < set.pipes.size(); ++i) {
    const Pipe& p = set.pipes[i];
    for (std::uint32_t s = 0; s < segment_count(p); ++s) {
      const glm::vec3 a = p.centreline[s], b = p.centreline[s + 1];
      const glm::vec3 ab = b - a;
      const float len2 = glm::dot(ab, ab);
      const float t = len2 > 0.0f ? glm::clamp(glm::dot(point - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
      const float d = glm::length(point - (a + t * ab));
      if (!(d <= threshold_m + p.radius_m)) continue;
      if (!best || d < best->distance_m) best = PipeSegmentRef{i, s, d};
    }
  }
  return best;
}

}  // namespace imc::mesh
