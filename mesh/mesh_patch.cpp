// Edit recording and patches of the half-edge mesh (see mesh.h "edit recording and
// patches"): the before-image of an edit, saved slot by slot as the edit first writes
// each one, and apply_patch, which swaps the mesh between the two sides of an edit.
#include <algorithm>
#include <utility>

#include "mesh/mesh.h"

namespace imc::mesh {

namespace {

void mark_chunk(Mesh::ChunkHashes& c, std::uint32_t idx) {
  const std::size_t chunk = idx / Mesh::kHashChunk;
  if (chunk >= c.dirty.size()) {
    c.dirty.resize(chunk + 1, 1);
    c.hash.resize(chunk + 1, 0);
  }
  c.dirty[chunk] = 1;
}

// The chunk hashes of an array that now has `n` elements: chunks past the end go, the
// chunk that holds the new end (partly cut or partly grown) is dirty.
void resize_chunks(Mesh::ChunkHashes& c, std::size_t old_n, std::size_t n) {
  const std::size_t chunks = (n + Mesh::kHashChunk - 1) / Mesh::kHashChunk;
  if (c.hash.size() > chunks) {
    c.hash.resize(chunks);
    c.dirty.resize(chunks);
  }
  if (old_n != n) {
    const std::size_t edge = std::min(old_n, n);
    if (edge < n || edge % Mesh::kHashChunk != 0)
      mark_chunk(c, static_cast<std::uint32_t>(std::min(edge, n == 0 ? 0 : n - 1)));
  }
}

template <class Rec, class IdT>
void mark_all(Mesh::PatchArray<Rec, IdT>& a, std::vector<std::uint32_t>& marks,
              std::uint32_t epoch) {
  if (marks.size() < a.slots) marks.resize(a.slots, 0);
  for (std::uint32_t id : a.ids) {
    if (id < marks.size()) marks[id] = epoch;
  }
}

template <class Rec, class IdT>
void start(Mesh::PatchArray<Rec, IdT>& a, std::size_t slots, std::size_t free_size,
           std::vector<std::uint32_t>& marks) {
  a = Mesh::PatchArray<Rec, IdT>{};
  a.slots = static_cast<std::uint32_t>(slots);
  a.free_keep = static_cast<std::uint32_t>(free_size);
  if (marks.size() < slots) marks.resize(slots, 0);
}

template <class Rec, class IdT>
bool changed(const Mesh::PatchArray<Rec, IdT>& a, std::size_t slots, std::size_t free_size) {
  return !a.empty() || a.slots != slots || a.free_keep != free_size;
}

// Swaps one record array and its free list to `p`'s side; `p` takes the current side.
// `before_write(id)` runs before a slot is overwritten or cut off, `after_write(id)`
// after it got `p`'s contents.
template <class Rec, class IdT, class Before, class After>
void swap_array(std::vector<Rec>& recs, std::vector<IdT>& free, Mesh::PatchArray<Rec, IdT>& p,
                Mesh::ChunkHashes& rec_chunks, Mesh::ChunkHashes& free_chunks,
                Before&& before_write, After&& after_write) {
  Mesh::PatchArray<Rec, IdT> q;
  const std::uint32_t current = static_cast<std::uint32_t>(recs.size());
  const std::uint32_t target = p.slots;
  q.slots = current;
  q.ids.reserve(p.ids.size() + (current > target ? current - target : 0));
  q.records.reserve(q.ids.capacity());
  for (std::uint32_t id : p.ids) {
    if (id >= current) continue;
    q.ids.push_back(id);
    q.records.push_back(recs[id]);
    before_write(id);
  }
  for (std::uint32_t id = target; id < current; ++id) {
    q.ids.push_back(id);
    q.records.push_back(recs[id]);
    before_write(id);
  }
  recs.resize(target);
  resize_chunks(rec_chunks, current, target);
  const std::size_t n = std::min(p.ids.size(), p.records.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t id = p.ids[i];
    if (id >= target) continue;  // only a corrupt patch names a slot its side lacks
    recs[id] = p.records[i];
    mark_chunk(rec_chunks, id);
    after_write(id);
  }
  // Free list: the shared prefix stays, the tails swap (both kept top first).
  const std::size_t keep = std::min<std::size_t>(p.free_keep, free.size());
  q.free_keep = static_cast<std::uint32_t>(keep);
  for (std::size_t k = free.size(); k > keep; --k) q.free_tail.push_back(free[k - 1]);
  const std::size_t old_free = free.size();
  free.resize(keep);
  for (std::size_t j = p.free_tail.size(); j > 0; --j) free.push_back(p.free_tail[j - 1]);
  resize_chunks(free_chunks, old_free, free.size());
  for (std::size_t k = keep; k < free.size(); ++k)
    mark_chunk(free_chunks, static_cast<std::uint32_t>(k));
  p = std::move(q);
}

}  // namespace

void Mesh::note_slow(VertexId v) {
  PatchArray<VertexRec, VertexId>& a = recorder_.before.vertices;
  if (v.idx >= a.slots || recorder_.vertex_marks[v.idx] == recorder_.epoch) return;
  recorder_.vertex_marks[v.idx] = recorder_.epoch;
  a.ids.push_back(v.idx);
  a.records.push_back(vertices_[v.idx]);
}

void Mesh::note_slow(HalfEdgeId h) {
  PatchArray<HalfEdgeRec, HalfEdgeId>& a = recorder_.before.halfedges;
  if (h.idx >= a.slots || recorder_.halfedge_marks[h.idx] == recorder_.epoch) return;
  recorder_.halfedge_marks[h.idx] = recorder_.epoch;
  a.ids.push_back(h.idx);
  a.records.push_back(halfedges_[h.idx]);
}

void Mesh::note_slow(FaceId f) {
  PatchArray<FaceRec, FaceId>& a = recorder_.before.faces;
  if (f.idx >= a.slots || recorder_.face_marks[f.idx] == recorder_.epoch) return;
  recorder_.face_marks[f.idx] = recorder_.epoch;
  a.ids.push_back(f.idx);
  a.records.push_back(faces_[f.idx]);
}

void Mesh::begin_recording() {
  if (++recorder_.epoch == 0) {  // marks wrapped: start clean
    std::fill(recorder_.vertex_marks.begin(), recorder_.vertex_marks.end(), 0);
    std::fill(recorder_.halfedge_marks.begin(), recorder_.halfedge_marks.end(), 0);
    std::fill(recorder_.face_marks.begin(), recorder_.face_marks.end(), 0);
    recorder_.epoch = 1;
  }
  recorder_.active = true;
  recorder_.before.params = params_;
  start(recorder_.before.vertices, vertices_.size(), free_vertices_.size(), recorder_.vertex_marks);
  start(recorder_.before.halfedges, halfedges_.size(), free_halfedges_.size(),
        recorder_.halfedge_marks);
  start(recorder_.before.faces, faces_.size(), free_faces_.size(), recorder_.face_marks);
}

void Mesh::resume_recording(Patch before) {
  begin_recording();
  recorder_.before = std::move(before);
  mark_all(recorder_.before.vertices, recorder_.vertex_marks, recorder_.epoch);
  mark_all(recorder_.before.halfedges, recorder_.halfedge_marks, recorder_.epoch);
  mark_all(recorder_.before.faces, recorder_.face_marks, recorder_.epoch);
}

bool Mesh::recording_changed() const {
  if (!recorder_.active) return false;
  const Patch& b = recorder_.before;
  return changed(b.vertices, vertices_.size(), free_vertices_.size()) ||
         changed(b.halfedges, halfedges_.size(), free_halfedges_.size()) ||
         changed(b.faces, faces_.size(), free_faces_.size()) || b.params != params_;
}

Mesh::Patch Mesh::end_recording() {
  recorder_.active = false;
  return std::exchange(recorder_.before, Patch{});
}

void Mesh::apply_patch(Patch& p) {
  const std::uint32_t old_v = vertex_slots(), old_h = halfedge_slots(), old_f = face_slots();
  auto unsharp = [&](std::uint32_t h) {  // the sharp count follows the live sharp records
    if (halfedges_[h].sharp && !halfedges_[h].deleted) --sharp_count_;
  };
  auto resharp = [&](std::uint32_t h) {
    if (halfedges_[h].sharp && !halfedges_[h].deleted) ++sharp_count_;
  };
  std::vector<FaceId> faces_touched;
  auto face_of = [&](std::uint32_t h) {
    const FaceId f = halfedges_[h].face;
    if (f.is_valid()) faces_touched.push_back(f);
  };
  std::vector<std::uint32_t> vertices_written, faces_written;
  swap_array(
      vertices_, free_vertices_, p.vertices, hash_cache_.vertices, hash_cache_.free_vertices,
      [](std::uint32_t) {}, [&](std::uint32_t v) { vertices_written.push_back(v); });
  swap_array(
      halfedges_, free_halfedges_, p.halfedges, hash_cache_.halfedges, hash_cache_.free_halfedges,
      [&](std::uint32_t h) {
        unsharp(h);
        face_of(h);
      },
      [&](std::uint32_t h) {
        resharp(h);
        face_of(h);
      });
  swap_array(
      faces_, free_faces_, p.faces, hash_cache_.faces, hash_cache_.free_faces, [](std::uint32_t) {},
      [&](std::uint32_t f) { faces_written.push_back(f); });
  std::swap(params_, p.params);
  normals_.resize(halfedges_.size(), glm::vec3(0.0f));
  for (std::uint32_t h : p.halfedges.ids) {
    if (h < normals_.size()) normals_[h] = glm::vec3(0.0f);
  }
  ++revision_;
  if (vertex_slots() < old_v || halfedge_slots() < old_h || face_slots() < old_f) {
    // Journal ids past the new ends would send consumers out of range: rescan.
    ++journal_generation_;
    ++journal_epoch_;
    vertex_journal_.clear();
    face_journal_.clear();
    return;
  }
  for (std::uint32_t v : vertices_written) log_vertex(VertexId(v));
  for (std::uint32_t f : faces_written) log_face(FaceId(f));
  for (FaceId f : faces_touched) {
    if (f.idx < faces_.size()) log_face(f);
  }
}

void Mesh::continue_journal_from(const Mesh& previous) {
  journal_generation_ = std::max(journal_generation_, previous.journal_generation_) + 1;
  ++journal_epoch_;
  vertex_journal_.clear();
  face_journal_.clear();
  vertex_logged_epoch_.clear();
  face_logged_epoch_.clear();
  ++revision_;
}

void Mesh::drop_derived() {
  normals_ = {};
  vertex_journal_ = {};
  face_journal_ = {};
  vertex_logged_epoch_ = {};
  face_logged_epoch_ = {};
  recorder_ = Recorder{};
}

void Mesh::restore_derived() {
  normals_.assign(halfedges_.size(), glm::vec3(0.0f));
}

}  // namespace imc::mesh
