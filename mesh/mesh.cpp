// Half-edge mesh storage, construction and traversal (see mesh.h).
#include "mesh/mesh.h"

#include <algorithm>
#include <utility>

namespace imc::mesh {

namespace {

std::string vid(VertexId v) {
  return std::to_string(v.idx);
}

void mark_chunk(Mesh::ChunkHashes& c, std::uint32_t idx) {
  const std::size_t chunk = idx / Mesh::kHashChunk;
  if (chunk >= c.dirty.size()) {
    c.dirty.resize(chunk + 1, 1);
    c.hash.resize(chunk + 1, 0);
  }
  c.dirty[chunk] = 1;
}

}  // namespace

// ---- change tracking ---------------------------------------------------------------

void Mesh::log_vertex(VertexId v) {
  if (vertex_logged_epoch_.size() <= v.idx) vertex_logged_epoch_.resize(vertices_.size(), 0);
  if (vertex_logged_epoch_[v.idx] == journal_epoch_) return;
  vertex_logged_epoch_[v.idx] = journal_epoch_;
  vertex_journal_.push_back(v);
  if (vertex_journal_.size() > 4 * (vertices_.size() + faces_.size()) + 4096) {
    vertex_journal_.clear();
    face_journal_.clear();
    ++journal_generation_;
    ++journal_epoch_;
  }
}

void Mesh::log_face(FaceId f) {
  if (face_logged_epoch_.size() <= f.idx) face_logged_epoch_.resize(faces_.size(), 0);
  if (face_logged_epoch_[f.idx] == journal_epoch_) return;
  face_logged_epoch_[f.idx] = journal_epoch_;
  face_journal_.push_back(f);
  if (face_journal_.size() > 4 * (vertices_.size() + faces_.size()) + 4096) {
    vertex_journal_.clear();
    face_journal_.clear();
    ++journal_generation_;
    ++journal_epoch_;
  }
}

void Mesh::touch(VertexId v) {
  ++revision_;
  mark_chunk(hash_cache_.vertices, v.idx);
  log_vertex(v);
}

void Mesh::touch(HalfEdgeId h) {
  ++revision_;
  mark_chunk(hash_cache_.halfedges, h.idx);
  const FaceId f = halfedges_[h.idx].face;
  if (f.is_valid() && f.idx < faces_.size()) log_face(f);
}

void Mesh::touch(FaceId f) {
  ++revision_;
  mark_chunk(hash_cache_.faces, f.idx);
  log_face(f);
}

Changes Mesh::changes_since(ChangeCursor& cursor) const {
  Changes out;
  // A cursor from another Mesh object (e.g. before a snapshot restore replaced the
  // mesh) may point past this journal's end: treat it like a stale generation.
  if (cursor.generation != journal_generation_ || cursor.vertex_pos > vertex_journal_.size() ||
      cursor.face_pos > face_journal_.size()) {
    out.everything = true;
  } else {
    out.vertices = std::span<const VertexId>(vertex_journal_).subspan(cursor.vertex_pos);
    out.faces = std::span<const FaceId>(face_journal_).subspan(cursor.face_pos);
  }
  cursor.generation = journal_generation_;
  cursor.vertex_pos = vertex_journal_.size();
  cursor.face_pos = face_journal_.size();
  ++journal_epoch_;  // later touches are logged again, so every cursor sees them
  return out;
}

// ---- allocation --------------------------------------------------------------------

VertexId Mesh::new_vertex() {
  VertexId v;
  if (!free_vertices_.empty()) {
    v = free_vertices_.back();
    note_pop(recorder_.before.vertices, free_vertices_);
    note(v);
    free_vertices_.pop_back();
    mark_chunk(hash_cache_.free_vertices, static_cast<std::uint32_t>(free_vertices_.size()));
    vertices_[v.idx] = VertexRec{};
  } else {
    v = VertexId(static_cast<std::uint32_t>(vertices_.size()));
    vertices_.emplace_back();
  }
  touch(v);
  return v;
}

HalfEdgeId Mesh::new_halfedge() {
  HalfEdgeId h;
  if (!free_halfedges_.empty()) {
    h = free_halfedges_.back();
    note_pop(recorder_.before.halfedges, free_halfedges_);
    note(h);
    free_halfedges_.pop_back();
    mark_chunk(hash_cache_.free_halfedges, static_cast<std::uint32_t>(free_halfedges_.size()));
    halfedges_[h.idx] = HalfEdgeRec{};
    normals_[h.idx] = glm::vec3(0.0f);
  } else {
    h = HalfEdgeId(static_cast<std::uint32_t>(halfedges_.size()));
    halfedges_.emplace_back();
    normals_.emplace_back(0.0f);
  }
  touch(h);
  return h;
}

FaceId Mesh::new_face() {
  FaceId f;
  if (!free_faces_.empty()) {
    f = free_faces_.back();
    note_pop(recorder_.before.faces, free_faces_);
    note(f);
    free_faces_.pop_back();
    mark_chunk(hash_cache_.free_faces, static_cast<std::uint32_t>(free_faces_.size()));
    faces_[f.idx] = FaceRec{};
  } else {
    f = FaceId(static_cast<std::uint32_t>(faces_.size()));
    faces_.emplace_back();
  }
  touch(f);
  return f;
}

void Mesh::delete_vertex(VertexId v) {
  note(v);
  touch(v);
  vertices_[v.idx] = VertexRec{};
  vertices_[v.idx].deleted = true;
  free_vertices_.push_back(v);
  mark_chunk(hash_cache_.free_vertices, static_cast<std::uint32_t>(free_vertices_.size() - 1));
}

void Mesh::delete_halfedge(HalfEdgeId h) {
  note(h);
  touch(h);
  if (halfedges_[h.idx].sharp && !halfedges_[h.idx].deleted) --sharp_count_;
  halfedges_[h.idx] = HalfEdgeRec{};
  halfedges_[h.idx].deleted = true;
  normals_[h.idx] = glm::vec3(0.0f);
  free_halfedges_.push_back(h);
  mark_chunk(hash_cache_.free_halfedges, static_cast<std::uint32_t>(free_halfedges_.size() - 1));
}

void Mesh::delete_face(FaceId f) {
  note(f);
  touch(f);
  faces_[f.idx] = FaceRec{};
  faces_[f.idx].deleted = true;
  free_faces_.push_back(f);
  mark_chunk(hash_cache_.free_faces, static_cast<std::uint32_t>(free_faces_.size() - 1));
}

// ---- raw setters -------------------------------------------------------------------

void Mesh::set_position(VertexId v, glm::vec3 p) {
  note(v);
  vertices_[v.idx].position = p;
  touch(v);
}
void Mesh::set_color(VertexId v, glm::vec4 c) {
  note(v);
  vertices_[v.idx].color = c;
  touch(v);
}
void Mesh::set_uv(VertexId v, glm::vec2 t) {
  note(v);
  vertices_[v.idx].uv = t;
  touch(v);
}
void Mesh::set_sharp(HalfEdgeId h, bool sharp) {
  set_sharp_flag(h, sharp);
  const HalfEdgeId m = mate(h);
  if (m.is_valid()) set_sharp_flag(m, sharp);
}
void Mesh::set_sharp_flag(HalfEdgeId h, bool sharp) {
  note(h);
  if (halfedges_[h.idx].sharp != sharp && !halfedges_[h.idx].deleted)
    sharp_count_ += sharp ? 1 : -1u;
  halfedges_[h.idx].sharp = sharp;
  touch(h);
}
void Mesh::set_params(const TessellationParams& p) {
  params_ = p;
  ++revision_;
}

void Mesh::set_halfedge(HalfEdgeId h, VertexId origin, HalfEdgeId next, HalfEdgeId prev,
                        HalfEdgeId mate, FaceId face) {
  note(h);
  HalfEdgeRec& r = halfedges_[h.idx];
  r.origin = origin;
  r.next = next;
  r.prev = prev;
  r.mate = mate;
  r.face = face;
  touch(h);
}
void Mesh::set_next(HalfEdgeId h, HalfEdgeId n) {
  note(h);
  halfedges_[h.idx].next = n;
  touch(h);
}
void Mesh::set_prev(HalfEdgeId h, HalfEdgeId p) {
  note(h);
  halfedges_[h.idx].prev = p;
  touch(h);
}
void Mesh::set_mate(HalfEdgeId h, HalfEdgeId m) {
  note(h);
  halfedges_[h.idx].mate = m;
  touch(h);
}
void Mesh::set_origin(HalfEdgeId h, VertexId v) {
  note(h);
  halfedges_[h.idx].origin = v;
  touch(h);
}
void Mesh::set_face(HalfEdgeId h, FaceId f) {
  note(h);
  halfedges_[h.idx].face = f;
  touch(h);
}
void Mesh::set_halfedge(FaceId f, HalfEdgeId h) {
  note(f);
  faces_[f.idx].halfedge = h;
  touch(f);
}
void Mesh::set_halfedge(VertexId v, HalfEdgeId h) {
  if (vertices_[v.idx].out == h) return;
  note(v);
  vertices_[v.idx].out = h;
  touch(v);
}

void Mesh::link_triangle(FaceId f, HalfEdgeId h0, HalfEdgeId h1, HalfEdgeId h2, VertexId a,
                         VertexId b, VertexId c) {
  note(h0);
  note(h1);
  note(h2);
  HalfEdgeRec& r0 = halfedges_[h0.idx];
  r0.origin = a;
  r0.next = h1;
  r0.prev = h2;
  r0.face = f;
  HalfEdgeRec& r1 = halfedges_[h1.idx];
  r1.origin = b;
  r1.next = h2;
  r1.prev = h0;
  r1.face = f;
  HalfEdgeRec& r2 = halfedges_[h2.idx];
  r2.origin = c;
  r2.next = h0;
  r2.prev = h1;
  r2.face = f;
  touch(h0);
  touch(h1);
  touch(h2);
  set_halfedge(f, h0);
}

void Mesh::adjust_outgoing(VertexId v, HalfEdgeId fallback) {
  HalfEdgeId start = halfedge(v);
  if (!start.is_valid() || !is_live(start) || origin(start) != v) start = fallback;
  if (!start.is_valid()) {
    set_halfedge(v, HalfEdgeId{});
    return;
  }
  // Walk clockwise until the fan ends (border) or closes (interior).
  HalfEdgeId h = start;
  for (std::uint32_t guard = 0; guard <= halfedge_slots(); ++guard) {
    const HalfEdgeId m = mate(h);
    if (!m.is_valid()) break;
    const HalfEdgeId cw = next(m);
    if (cw == start) break;
    h = cw;
  }
  set_halfedge(v, is_border(h) ? h : start);
}

void Mesh::release_storage(std::vector<VertexRec>& v, std::vector<HalfEdgeRec>& h,
                           std::vector<FaceRec>& f) {
  v = std::move(vertices_);
  h = std::move(halfedges_);
  f = std::move(faces_);
  v.clear();
  h.clear();
  f.clear();
  assign({}, {}, {}, {}, {}, {}, params_);
}

void Mesh::assign(std::vector<VertexRec> v, std::vector<HalfEdgeRec> h, std::vector<FaceRec> f,
                  std::vector<VertexId> fv, std::vector<HalfEdgeId> fh, std::vector<FaceId> ff,
                  const TessellationParams& params) {
  vertices_ = std::move(v);
  halfedges_ = std::move(h);
  faces_ = std::move(f);
  free_vertices_ = std::move(fv);
  free_halfedges_ = std::move(fh);
  free_faces_ = std::move(ff);
  params_ = params;
  normals_.assign(halfedges_.size(), glm::vec3(0.0f));
  sharp_count_ = 0;
  for (const HalfEdgeRec& r : halfedges_) sharp_count_ += (r.sharp && !r.deleted) ? 1 : 0;
  hash_cache_ = HashCache{};
  recorder_.active = false;
  recorder_.before = Patch{};
  ++revision_;
  ++journal_generation_;
  ++journal_epoch_;
  vertex_journal_.clear();
  face_journal_.clear();
  vertex_logged_epoch_.clear();
  face_logged_epoch_.clear();
}

// ---- construction ------------------------------------------------------------------

VertexId Mesh::add_vertex(glm::vec3 position) {
  const VertexId v = new_vertex();
  set_position(v, position);
  return v;
}

namespace {

// add_face's refusals: a caller's element that does not exist or does not fit
// (invalid_argument), or a face the half-edge structure cannot hold (bad_structure).
base::Error add_face_error(base::ErrorKind kind, std::string why) {
  return base::Error{kind, "add_face", {}, std::move(why)};
}
constexpr base::ErrorKind kNoSuchElement = base::ErrorKind::invalid_argument;
constexpr base::ErrorKind kNonManifold = base::ErrorKind::bad_structure;

}  // namespace

base::Result<FaceId> Mesh::check_new_face(VertexId a, VertexId b, VertexId c) const {
  const std::array<VertexId, 3> vs{a, b, c};
  for (VertexId v : vs) {
    if (!is_live(v)) return add_face_error(kNoSuchElement, "vertex " + vid(v) + " does not exist");
  }
  if (a == b || b == c || c == a) {
    return add_face_error(kNoSuchElement,
                          "repeated vertex in (" + vid(a) + ", " + vid(b) + ", " + vid(c) + ")");
  }
  for (int i = 0; i < 3; ++i) {
    const VertexId u = vs[(i + 2) % 3], v = vs[i], w = vs[(i + 1) % 3];
    if (find_halfedge(v, w).is_valid()) {
      return add_face_error(kNonManifold,
                            "edge " + vid(v) + "->" + vid(w) +
                                " already has a face (non-manifold edge or flipped orientation)");
    }
    if (is_isolated(v)) continue;
    const HalfEdgeId out_mate = find_halfedge(v, u);  // becomes mate of the new u->v
    const HalfEdgeId in_mate = find_halfedge(w, v);   // becomes mate of the new v->w
    if (!is_border(v) || (!out_mate.is_valid() && !in_mate.is_valid())) {
      return add_face_error(kNonManifold, "vertex " + vid(v) + " would become non-manifold");
    }
  }
  return FaceId{};
}

base::Result<FaceId> Mesh::add_face(VertexId a, VertexId b, VertexId c) {
  base::Result<FaceId> check = check_new_face(a, b, c);
  if (!check) return check;
  const std::array<VertexId, 3> vs{a, b, c};
  std::array<HalfEdgeId, 3> mates;
  for (int i = 0; i < 3; ++i) mates[i] = find_halfedge(vs[(i + 1) % 3], vs[i]);
  const FaceId f = new_face();
  const HalfEdgeId h0 = new_halfedge(), h1 = new_halfedge(), h2 = new_halfedge();
  link_triangle(f, h0, h1, h2, a, b, c);
  const std::array<HalfEdgeId, 3> hs{h0, h1, h2};
  for (int i = 0; i < 3; ++i) {
    if (mates[i].is_valid()) {
      set_mate(hs[i], mates[i]);
      set_mate(mates[i], hs[i]);
      if (is_sharp(mates[i])) set_sharp_flag(hs[i], true);
    }
  }
  for (int i = 0; i < 3; ++i) adjust_outgoing(vs[i], hs[i]);
  return f;
}

base::Result<FaceId> Mesh::add_face(HalfEdgeId e0, HalfEdgeId e1) {
  if (!is_live(e0) || !is_live(e1))
    return add_face_error(kNoSuchElement, "half-edge does not exist");
  if (!is_border(e0) || !is_border(e1)) {
    return add_face_error(kNoSuchElement, "half-edges " + std::to_string(e0.idx) + " and " +
                                              std::to_string(e1.idx) + " must both be on a border");
  }
  if (target(e0) != origin(e1)) {
    return add_face_error(kNoSuchElement, "half-edge " + std::to_string(e1.idx) +
                                              " does not start where " + std::to_string(e0.idx) +
                                              " ends");
  }
  return add_face(target(e1), target(e0), origin(e0));
}

base::Result<FaceId> Mesh::add_face(HalfEdgeId e, VertexId v) {
  if (!is_live(e)) return add_face_error(kNoSuchElement, "half-edge does not exist");
  if (!is_border(e)) {
    return add_face_error(kNoSuchElement,
                          "half-edge " + std::to_string(e.idx) + " is not on a border");
  }
  return add_face(target(e), origin(e), v);
}

// ---- traversal ---------------------------------------------------------------------

std::array<VertexId, 3> Mesh::face_vertices(FaceId f) const {
  const HalfEdgeId h = halfedge(f);
  return {origin(h), origin(next(h)), origin(prev(h))};
}

std::array<HalfEdgeId, 3> Mesh::face_halfedges(FaceId f) const {
  const HalfEdgeId h = halfedge(f);
  return {h, next(h), prev(h)};
}

HalfEdgeId Mesh::vertex_cw(HalfEdgeId h) const {
  const HalfEdgeId m = mate(h);
  return m.is_valid() ? next(m) : HalfEdgeId{};
}

bool Mesh::is_border(VertexId v) const {
  const HalfEdgeId h = halfedge(v);
  return h.is_valid() && is_border(h);
}

bool Mesh::is_border(FaceId f) const {
  for (HalfEdgeId h : face_halfedges(f)) {
    if (is_border(h)) return true;
  }
  return false;
}

std::uint32_t Mesh::degree(VertexId v) const {
  std::uint32_t n = 0;
  for_each_neighbor(v, [&](VertexId) { ++n; });
  return n;
}

std::vector<HalfEdgeId> Mesh::outgoing_halfedges(VertexId v) const {
  std::vector<HalfEdgeId> out;
  for_each_outgoing(v, [&](HalfEdgeId h) { out.push_back(h); });
  return out;
}

std::vector<VertexId> Mesh::adjacent_vertices(VertexId v) const {
  std::vector<VertexId> out;
  for_each_neighbor(v, [&](VertexId w) { out.push_back(w); });
  return out;
}

std::vector<FaceId> Mesh::adjacent_faces(VertexId v) const {
  std::vector<FaceId> out;
  for_each_outgoing(v, [&](HalfEdgeId h) { out.push_back(face(h)); });
  return out;
}

HalfEdgeId Mesh::find_halfedge(VertexId v0, VertexId v1) const {
  HalfEdgeId found;
  for_each_outgoing(v0, [&](HalfEdgeId h) {
    if (!found.is_valid() && target(h) == v1) found = h;
  });
  return found;
}

HalfEdgeId Mesh::next_border(HalfEdgeId h) const {
  HalfEdgeId g = next(h);
  for (std::uint32_t guard = 0; guard <= halfedge_slots(); ++guard) {
    const HalfEdgeId m = mate(g);
    if (!m.is_valid()) return g;
    g = next(m);
  }
  return {};
}

HalfEdgeId Mesh::prev_border(HalfEdgeId h) const {
  HalfEdgeId g = prev(h);
  for (std::uint32_t guard = 0; guard <= halfedge_slots(); ++guard) {
    const HalfEdgeId m = mate(g);
    if (!m.is_valid()) return g;
    g = prev(m);
  }
  return {};
}

std::vector<HalfEdgeId> Mesh::border_loop(HalfEdgeId h) const {
  std::vector<HalfEdgeId> loop;
  if (!is_live(h) || !is_border(h)) return loop;
  HalfEdgeId g = h;
  do {
    loop.push_back(g);
    g = next_border(g);
  } while (g.is_valid() && g != h && loop.size() <= halfedge_slots());
  return loop;
}

std::vector<HalfEdgeId> Mesh::border_loops() const {
  std::vector<HalfEdgeId> reps;
  std::vector<std::uint8_t> seen(halfedges_.size(), 0);
  for (std::uint32_t i = 0; i < halfedges_.size(); ++i) {
    const HalfEdgeId h(i);
    if (seen[i] || halfedges_[i].deleted || !is_border(h)) continue;
    reps.push_back(h);  // smallest id of its loop: loops are visited in id order
    for (HalfEdgeId g : border_loop(h)) seen[g.idx] = 1;
  }
  return reps;
}

}  // namespace imc::mesh
