// Bytes, sizes and digest of the undo history (see undo_history.h,
// docs/scene_format.md §7).
#include <bit>
#include <string>

#include <xxhash.h>

#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "protocol/bytes.h"
#include "replica/scene.h"
#include "replica/scene_fields.h"
#include "replica/scene_objects.h"
#include "replica/undo_history.h"

namespace imc::replica {
namespace {

using protocol::Bytes;

constexpr std::size_t kSectionHeaderBytes = 4 + 8 + 1 + 4 + 4;
constexpr std::size_t kEntryHeaderBytes = 1 + 8 + 8 + 1;
constexpr std::uint8_t kWholeMesh = 1;
constexpr std::uint8_t kHasCreation = 2;
constexpr std::uint8_t kHasObjects = 4;

void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint8_t flags_of(const Edit& e) {
  return static_cast<std::uint8_t>((e.mesh ? kWholeMesh : 0) | (e.creation ? kHasCreation : 0) |
                                   (e.objects ? kHasObjects : 0));
}

// An object edit's other side (§7.2): active and next id, the transforms, the ids it
// lacks, then the objects it has (each as the objects section holds one). S is
// protocol::Writer or HashWriter; the objects go through `object`.
template <class S, class F>
void objects_change_fields(S& s, ObjectsChange& c, F&& object) {
  s.u32("objects active_id", c.active_id);
  s.u32("objects next_id", c.next_id);
  s.u32("objects transforms", static_cast<std::uint32_t>(c.transforms.size()));
  for (auto& [id, t] : c.transforms) {
    s.u32("object_id", id);
    fields::transform_fields(s, t);
  }
  s.u32("objects absent", static_cast<std::uint32_t>(c.absent.size()));
  for (std::uint32_t& id : c.absent) s.u32("object_id", id);
  s.u32("objects present", static_cast<std::uint32_t>(c.present.size()));
  for (const SceneObject& o : c.present) object(o);
}

std::uint64_t objects_change_digest(const ObjectsChange& c, std::uint64_t* len = nullptr) {
  fields::HashWriter w;
  std::uint64_t objects_len = 0;
  objects_change_fields(w, const_cast<ObjectsChange&>(c), [&](const SceneObject& o) {
    w.u64("object", SceneObjects::object_digest(o, true));
    objects_len += SceneObjects::object_size(o) - 8;
  });
  if (len) *len = w.size() + objects_len;  // the digests stand in for the objects' bytes
  return w.digest();
}

base::Result<ObjectsChange> decode_objects_change(protocol::Reader& r,
                                                  std::span<const std::uint8_t> b,
                                                  std::uint64_t at) {
  ObjectsChange c;
  std::uint32_t n = 0;
  r.u32("objects active_id", c.active_id);
  r.u32("objects next_id", c.next_id);
  if (!r.count("objects transforms", n, 36)) return r.error();
  c.transforms.resize(n);
  for (auto& [id, t] : c.transforms) {
    r.u32("object_id", id);
    fields::transform_fields(r, t);
  }
  if (!r.count("objects absent", n, 4)) return r.error();
  c.absent.resize(n);
  for (std::uint32_t& id : c.absent) r.u32("object_id", id);
  if (!r.count("objects present", n, 8)) return r.error();
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::size_t from = static_cast<std::size_t>(r.offset() - at);
    std::size_t used = 0;
    auto o = SceneObjects::decode_object(b.subspan(from), r.offset(), used);
    if (!o) return o.error();
    c.present.push_back(std::move(o.value()));
    r.skip("object", used);
  }
  if (!r.ok()) return r.error();
  return c;
}

std::uint64_t doc_digest(const DocumentState& d, std::uint64_t* len = nullptr) {
  fields::HashWriter w;
  fields::document_fields(w, const_cast<DocumentState&>(d));  // the writer never modifies
  if (len) *len = w.size();
  return w.digest();
}

std::uint64_t creation_digest(const CreationRecord& c, std::uint64_t* len = nullptr) {
  fields::HashWriter w;
  fields::creation_fields(w, const_cast<CreationRecord&>(c));
  if (len) *len = w.size();
  return w.digest();
}

// The entry manifest (§7.4): header fields and the digests of its parts.
std::uint64_t entry_digest(const Edit& e, std::uint64_t doc, std::uint64_t mesh_part) {
  std::uint8_t m[kEntryHeaderBytes + 32];
  m[0] = static_cast<std::uint8_t>(e.kind);
  put_u64(m + 1, e.first_seq);
  put_u64(m + 9, e.last_seq);
  m[17] = flags_of(e);
  put_u64(m + 18, doc);
  put_u64(m + 26, e.creation ? creation_digest(*e.creation) : 0);
  put_u64(m + 34, mesh_part);
  // Scene mode: the other side of the object table, only where there is one (so the
  // digests of edits from before scene mode stay what they were).
  if (!e.objects) return XXH3_64bits(m, sizeof m - 8);
  put_u64(m + 42, objects_change_digest(*e.objects));
  return XXH3_64bits(m, sizeof m);
}

std::uint64_t sealed_entry_digest(const Edit& e, bool cached) {
  const std::uint64_t mesh_part =
      e.mesh ? (cached ? mesh::state_hash(*e.mesh) : mesh::full_state_hash(*e.mesh))
             : mesh::patch_digest(e.patch);
  return entry_digest(e, doc_digest(e.doc), mesh_part);
}

// Bytes of one entry after its length prefix; `patch` is the patch to write (the open
// edit's is still in the mesh's recorder).
void encode_entry(const Edit& e, const mesh::Mesh::Patch& patch, Bytes& out) {
  protocol::Writer w(out);
  w.u8("kind", static_cast<std::uint8_t>(e.kind));
  w.u64("first_seq", e.first_seq);
  w.u64("last_seq", e.last_seq);
  w.u8("flags", flags_of(e));
  fields::document_fields(w, const_cast<DocumentState&>(e.doc));
  if (e.creation) fields::creation_fields(w, const_cast<CreationRecord&>(*e.creation));
  if (e.objects) {
    objects_change_fields(w, const_cast<ObjectsChange&>(*e.objects),
                          [&](const SceneObject& o) { SceneObjects::encode_object(o, out); });
  }
  if (e.mesh) {
    const std::size_t at = out.size();
    out.resize(at + mesh::serialized_size(*e.mesh));
    mesh::serialize_to(*e.mesh, out.data() + at);
  } else {
    mesh::encode_patch(patch, out);
  }
}

std::uint64_t entry_size(const Edit& e, const mesh::Mesh::Patch& patch) {
  std::uint64_t doc_len = 0, creation_len = 0;
  (void)doc_digest(e.doc, &doc_len);
  if (e.creation) (void)creation_digest(*e.creation, &creation_len);
  std::uint64_t objects_len = 0;
  if (e.objects) (void)objects_change_digest(*e.objects, &objects_len);
  return 8 + kEntryHeaderBytes + doc_len + creation_len + objects_len +
         (e.mesh ? mesh::serialized_size(*e.mesh) : mesh::patch_size(patch));
}

base::Error history_error(base::ErrorKind kind, std::uint64_t offset, std::string field,
                          std::string expected, std::string got) {
  return base::Error{
      kind,          "scene", base::at_offset(offset), std::move(field), std::move(expected),
      std::move(got)};
}

// The ids a document holds must name slots of its side's mesh (as check_ids in
// scene_codec.cpp for the live state).
base::Status check_document(const DocumentState& d, std::uint32_t slots, std::uint64_t at) {
  auto bad = [&](const char* field, std::uint32_t id) -> base::Status {
    return history_error(base::ErrorKind::bad_value, at, field,
                         "a vertex id < " + std::to_string(slots), std::to_string(id));
  };
  const mesh::DragSelection& sel = d.drag.selection;
  if (sel.centre.is_valid() && sel.centre.idx >= slots)
    return bad("edit selection_centre", sel.centre.idx);
  for (mesh::VertexId v : sel.vertices) {
    if (v.idx >= slots) return bad("edit selection_vertex", v.idx);
  }
  for (const mesh::Pipe& p : d.pipes.set.pipes) {
    for (const mesh::PipeEnd* e : {&p.front, &p.back}) {
      for (mesh::VertexId v : e->ring) {
        if (v.idx >= slots) return bad("edit pipe_ring_vertex", v.idx);
      }
    }
  }
  if (d.pipes.drawing && d.pipes.active.pipe >= d.pipes.set.pipes.size()) {
    return history_error(base::ErrorKind::bad_value, at, "edit pipe_active",
                         "< " + std::to_string(d.pipes.set.pipes.size()),
                         std::to_string(d.pipes.active.pipe));
  }
  return base::Ok{};
}

// One entry (its `len` bytes at `at`): header, document, creation, then the mesh part.
base::Result<Edit> decode_entry(std::span<const std::uint8_t> b, std::uint64_t at) {
  protocol::Reader r(b, "scene", at, fields::section_limits());
  Edit e;
  std::uint8_t kind = 0, flags = 0;
  r.u8("edit kind", kind);
  r.u64("edit first_seq", e.first_seq);
  r.u64("edit last_seq", e.last_seq);
  r.u8("edit flags", flags);
  if (!r.ok()) return r.error();
  if (kind > static_cast<std::uint8_t>(kLastEditKind)) {
    return history_error(base::ErrorKind::bad_value, at, "edit kind",
                         "0.." + std::to_string(static_cast<int>(kLastEditKind)),
                         std::to_string(kind));
  }
  e.kind = static_cast<EditKind>(kind);
  if (flags > (kWholeMesh | kHasCreation | kHasObjects)) {
    return history_error(base::ErrorKind::bad_value, at + 17, "edit flags", "0..7",
                         std::to_string(flags));
  }
  fields::document_fields(r, e.doc);
  if (r.ok() && (flags & kHasCreation)) {
    e.creation.emplace();
    fields::creation_fields(r, *e.creation);
  }
  if (r.ok() && (flags & kHasObjects)) {
    auto c = decode_objects_change(r, b, at);
    if (!c) return c.error();
    e.objects = std::move(c.value());
  }
  if (!r.ok()) return r.error();
  const std::size_t rest_at = static_cast<std::size_t>(r.offset() - at);
  const std::span<const std::uint8_t> rest = b.subspan(rest_at);
  std::uint32_t slots = 0;
  if (flags & kWholeMesh) {
    auto m = mesh::deserialize(rest);
    if (!m) {
      return history_error(base::ErrorKind::bad_value, at + rest_at, "edit mesh",
                           "canonical mesh bytes", m.error().message());
    }
    e.mesh = std::move(m.value());
    e.mesh->drop_derived();
    slots = e.mesh->vertex_slots();
  } else {
    auto p = mesh::decode_patch(rest, at + rest_at);
    if (!p) return p.error();
    e.patch = std::move(p.value());
    slots = e.patch.vertices.slots;
  }
  if (auto s = check_document(e.doc, slots, at); !s) return std::move(s).error();
  return e;
}

}  // namespace

void UndoHistory::refresh(Edit& e) const {
  e.size = entry_size(e, e.patch);
  e.digest = sealed_entry_digest(e, true);
}

std::uint64_t UndoHistory::digest(const Scene& scene, bool cached) const {
  const std::size_t sealed_undo = undo_.size() - (open_ ? 1 : 0);
  std::uint64_t sealed = 0;
  if (cached && sealed_digest_) {
    sealed = *sealed_digest_;
  } else {
    std::vector<std::uint8_t> list(8 * (sealed_undo + redo_.size()));
    std::size_t k = 0;
    auto add = [&](const Edit& e) {
      std::uint64_t d = 0;
      if (cached && e.digest) {
        d = *e.digest;
      } else {
        d = sealed_entry_digest(e, cached);
        if (cached) e.digest = d;
      }
      put_u64(list.data() + 8 * k++, d);
    };
    for (std::size_t i = 0; i < sealed_undo; ++i) add(undo_[i]);
    for (const Edit& e : redo_) add(e);
    sealed = XXH3_64bits(list.data(), list.size());
    if (cached) sealed_digest_ = sealed;
  }
  std::uint64_t open = 0;
  if (open_) {
    const Edit& e = undo_.back();
    std::uint64_t doc = 0;
    if (cached && open_doc_digest_) {
      doc = *open_doc_digest_;
    } else {
      doc = doc_digest(e.doc);
      if (cached) open_doc_digest_ = doc;
    }
    std::uint64_t mesh_part = 0;
    if (e.mesh) {
      mesh_part = cached ? mesh::state_hash(*e.mesh) : mesh::full_state_hash(*e.mesh);
    } else if (scene.mesh().is_recording()) {
      mesh_part = mesh::patch_digest(scene.mesh().recording(), cached ? &open_cache_ : nullptr);
    }
    open = entry_digest(e, doc, mesh_part);
  }
  std::uint8_t m[4 + 8 + 1 + 4 + 4 + 8 + 8];
  for (int i = 0; i < 4; ++i) m[i] = static_cast<std::uint8_t>(limits_.max_edits >> (8 * i));
  put_u64(m + 4, limits_.max_bytes);
  m[12] = open_ ? 1 : 0;
  for (int i = 0; i < 4; ++i) m[13 + i] = static_cast<std::uint8_t>(undo_.size() >> (8 * i));
  for (int i = 0; i < 4; ++i) m[17 + i] = static_cast<std::uint8_t>(redo_.size() >> (8 * i));
  put_u64(m + 21, sealed);
  put_u64(m + 29, open);
  return XXH3_64bits(m, sizeof m);
}

void UndoHistory::encode(const Scene& scene, std::vector<std::uint8_t>& out) const {
  protocol::Writer w(out);
  w.u32("max_edits", limits_.max_edits);
  w.u64("max_bytes", limits_.max_bytes);
  w.u8("open", open_ ? 1 : 0);
  w.u32("undo_count", static_cast<std::uint32_t>(undo_.size()));
  w.u32("redo_count", static_cast<std::uint32_t>(redo_.size()));
  auto entry = [&](const Edit& e, const mesh::Mesh::Patch& patch) {
    const std::size_t at = out.size();
    out.resize(at + 8);
    encode_entry(e, patch, out);
    put_u64(out.data() + at, out.size() - at - 8);
  };
  for (std::size_t i = 0; i < undo_.size(); ++i) {
    const bool is_open = open_ && i + 1 == undo_.size();
    entry(undo_[i],
          is_open && scene.mesh().is_recording() ? scene.mesh().recording() : undo_[i].patch);
  }
  for (const Edit& e : redo_) entry(e, e.patch);
}

std::vector<std::size_t> UndoHistory::entry_offsets(std::span<const std::uint8_t> b) {
  std::vector<std::size_t> cuts;
  if (b.size() < kSectionHeaderBytes) return cuts;
  const std::uint64_t n =
      std::uint64_t{protocol::load_u32(b.data() + 13)} + protocol::load_u32(b.data() + 17);
  std::uint64_t at = kSectionHeaderBytes;
  for (std::uint64_t i = 0; i < n && at + 8 <= b.size(); ++i) {
    cuts.push_back(static_cast<std::size_t>(at));
    const std::uint64_t len = protocol::load_u64(b.data() + at);
    if (len > b.size() - at - 8) break;
    at += 8 + len;
  }
  return cuts;
}

base::Status UndoHistory::decode(std::span<const std::uint8_t> b, std::uint64_t base,
                                 Scene& scene) {
  UndoHistory h;
  protocol::Reader r(b, "scene", base, fields::section_limits());
  std::uint8_t open = 0;
  std::uint32_t undo_count = 0, redo_count = 0;
  r.u32("undo max_edits", h.limits_.max_edits);
  r.u64("undo max_bytes", h.limits_.max_bytes);
  r.u8("undo open", open);
  r.u32("undo_count", undo_count);
  r.u32("redo_count", redo_count);
  if (!r.ok()) return r.error();
  if (h.limits_ != clamp_limits(h.limits_.max_edits, h.limits_.max_bytes)) {
    return history_error(base::ErrorKind::bad_value, base, "undo limits",
                         "1.." + std::to_string(kMaxUndoEdits) + " edits, 1 MiB..1 TiB",
                         std::to_string(h.limits_.max_edits) + " edits, " +
                             std::to_string(h.limits_.max_bytes) + " bytes");
  }
  if (open > 1 || (open == 1 && undo_count == 0)) {
    return history_error(base::ErrorKind::bad_value, base + 12, "undo open", "0, or 1 with an edit",
                         std::to_string(open));
  }
  const std::uint64_t total = std::uint64_t{undo_count} + redo_count;
  if (total * (8 + kEntryHeaderBytes) > b.size() - kSectionHeaderBytes) {
    return history_error(base::ErrorKind::truncated_body, base + 13, "undo entries",
                         std::to_string(total * (8 + kEntryHeaderBytes)),
                         std::to_string(b.size() - kSectionHeaderBytes));
  }
  std::uint64_t at = kSectionHeaderBytes;
  for (std::uint64_t i = 0; i < total; ++i) {
    if (b.size() - at < 8) {
      return history_error(base::ErrorKind::truncated_body, base + at, "undo entry length", "8",
                           std::to_string(b.size() - at));
    }
    const std::uint64_t len = protocol::load_u64(b.data() + at);
    if (len > b.size() - at - 8) {
      return history_error(base::ErrorKind::truncated_body, base + at, "undo entry",
                           std::to_string(len), std::to_string(b.size() - at - 8));
    }
    auto e = decode_entry(
        b.subspan(static_cast<std::size_t>(at + 8), static_cast<std::size_t>(len)), base + at + 8);
    if (!e) return e.error();
    (i < undo_count ? h.undo_ : h.redo_).push_back(std::move(e.value()));
    at += 8 + len;
  }
  if (at != b.size()) {
    return history_error(base::ErrorKind::trailing_bytes, base + at, "undo history", "",
                         std::to_string(b.size() - at));
  }
  h.open_ = open == 1;
  const std::size_t sealed = h.undo_.size() - (h.open_ ? 1 : 0);
  for (std::size_t i = 0; i < sealed; ++i) h.refresh(h.undo_[i]);
  for (Edit& e : h.redo_) h.refresh(e);
  if (h.open_ && !h.undo_.back().mesh && !h.undo_.back().objects) {  // a patch being recorded
    if (h.undo_.back().patch.vertices.slots > scene.mesh_.vertex_slots() ||
        h.undo_.back().patch.halfedges.slots > scene.mesh_.halfedge_slots() ||
        h.undo_.back().patch.faces.slots > scene.mesh_.face_slots()) {
      return history_error(base::ErrorKind::bad_value, base, "open edit",
                           "slot counts at most the mesh's", "more");
    }
    scene.mesh_.resume_recording(std::move(h.undo_.back().patch));
    h.undo_.back().patch = mesh::Mesh::Patch{};
  }
  scene.history_ = std::move(h);
  return base::Ok{};
}

}  // namespace imc::replica
