// Scene mode: OBJECT, the object-table swap and the objects section (scene_objects.h).
#include "replica/scene_objects.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

#include <xxhash.h>

#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "protocol/bytes.h"
#include "replica/scene.h"
#include "replica/scene_fields.h"
#include "replica/scene_modelling.h"

namespace imc::replica {
namespace {

using protocol::Bytes;
using protocol::ObjectOp;

void put_u64_at(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

base::Error objects_error(base::ErrorKind kind, std::uint64_t offset, std::string field,
                          std::string expected, std::string got) {
  return base::Error{
      kind,          "scene", base::at_offset(offset), std::move(field), std::move(expected),
      std::move(got)};
}

std::size_t parked_index(const ObjectTable& t, std::uint32_t id) {
  for (std::size_t i = 0; i < t.parked.size(); ++i) {
    if (t.parked[i].id == id) return i;
  }
  return t.parked.size();
}

void insert_parked(ObjectTable& t, SceneObject o) {
  auto at = std::lower_bound(t.parked.begin(), t.parked.end(), o.id,
                             [](const SceneObject& p, std::uint32_t id) { return p.id < id; });
  t.parked.insert(at, std::move(o));
}

// The ids an object's document holds must name slots of its own mesh (as check_ids in
// scene_codec.cpp for the active object).
base::Status check_object_ids(const SceneObject& o, std::uint64_t at) {
  const std::uint32_t slots = o.mesh.vertex_slots();
  auto bad = [&](const char* field, std::uint32_t id) -> base::Status {
    return objects_error(base::ErrorKind::bad_value, at, field,
                         "a vertex id < " + std::to_string(slots), std::to_string(id));
  };
  const mesh::DragSelection& sel = o.doc.drag.selection;
  if (sel.centre.is_valid() && sel.centre.idx >= slots)
    return bad("object selection_centre", sel.centre.idx);
  for (mesh::VertexId v : sel.vertices) {
    if (v.idx >= slots) return bad("object selection_vertex", v.idx);
  }
  for (const mesh::Pipe& p : o.doc.pipes.set.pipes) {
    for (const mesh::PipeEnd* e : {&p.front, &p.back}) {
      for (mesh::VertexId v : e->ring) {
        if (v.idx >= slots) return bad("object pipe_ring_vertex", v.idx);
      }
    }
  }
  if (o.doc.pipes.drawing && o.doc.pipes.active.pipe >= o.doc.pipes.set.pipes.size())
    return objects_error(base::ErrorKind::bad_value, at, "object pipe_active",
                         "< " + std::to_string(o.doc.pipes.set.pipes.size()),
                         std::to_string(o.doc.pipes.active.pipe));
  return base::Ok{};
}

std::string float_text(float f) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g (0x%08x)", static_cast<double>(f),
                std::bit_cast<std::uint32_t>(f));
  return buf;
}

}  // namespace

// ---- the swap -------------------------------------------------------------------------

struct ObjectSwap {
  // The active object into the parked list (its mesh, creation, document and transform).
  static void park_active(Scene& s) {
    ModellerState& m = s.state_;
    SceneObject o;
    o.id = s.objects_.active_id;
    o.transform = s.objects_.active_transform;
    o.creation = std::move(s.creation_);
    o.doc.selected_piece = m.selected_piece;
    o.doc.drag = std::move(m.drag);
    o.doc.pipes = std::move(m.pipes);
    o.mesh = std::move(s.mesh_);
    s.creation_ = CreationRecord{};
    m.selected_piece = 0;
    m.drag = DragState{};
    m.pipes = PipeState{};
    s.mesh_ = mesh::Mesh{};
    s.objects_.active_transform = Transform{};
    insert_parked(s.objects_, std::move(o));
  }

  // Parked object `id` (present: checked by the callers) becomes the active one.
  static void unpark(Scene& s, std::uint32_t id) {
    ObjectTable& t = s.objects_;
    std::size_t i = parked_index(t, id);
    if (i == t.parked.size()) {  // only from a history that lies: an empty object then
      SceneObject empty;
      empty.id = id;
      insert_parked(t, std::move(empty));
      i = parked_index(t, id);
    }
    SceneObject& o = t.parked[i];
    ModellerState& m = s.state_;
    s.mesh_ = std::move(o.mesh);
    s.creation_ = std::move(o.creation);
    m.selected_piece = o.doc.selected_piece;
    m.drag = std::move(o.doc.drag);
    m.pipes = std::move(o.doc.pipes);
    t.active_transform = o.transform;
    t.active_id = id;
    t.parked.erase(t.parked.begin() + static_cast<std::ptrdiff_t>(i));
  }
};

void SceneObjects::swap(Scene& s, ObjectsChange& c) {
  // Every consumer of the active mesh's change journal (picking grids, GPU buffers)
  // must rescan whatever mesh is active afterwards.
  mesh::Mesh marker;
  marker.continue_journal_from(s.mesh_);
  ObjectSwap::park_active(s);
  ObjectTable& t = s.objects_;
  for (auto& [id, transform] : c.transforms) {
    const std::size_t i = parked_index(t, id);
    if (i < t.parked.size()) std::swap(t.parked[i].transform, transform);
  }
  std::vector<SceneObject> removed;
  for (std::uint32_t id : c.absent) {
    const std::size_t i = parked_index(t, id);
    if (i == t.parked.size()) continue;
    removed.push_back(std::move(t.parked[i]));
    t.parked.erase(t.parked.begin() + static_cast<std::ptrdiff_t>(i));
  }
  std::vector<std::uint32_t> inserted;
  for (SceneObject& o : c.present) {
    if (parked_index(t, o.id) != t.parked.size()) continue;  // a lying history: kept out
    inserted.push_back(o.id);
    insert_parked(t, std::move(o));
  }
  c.present = std::move(removed);
  c.absent = std::move(inserted);
  std::swap(t.active_id, c.active_id);
  std::swap(t.next_id, c.next_id);
  ObjectSwap::unpark(s, t.active_id);
  s.mesh_.continue_journal_from(marker);
  s.creation_hash_.reset();
  s.objects_digest_.reset();
}

const mesh::Mesh* SceneObjects::mesh_of(const Scene& s, std::uint32_t id) {
  if (id == s.objects_.active_id) return &s.mesh_;
  const SceneObject* o = s.objects_.find(id);
  return o ? &o->mesh : nullptr;
}

// ---- OBJECT ---------------------------------------------------------------------------

std::string SceneObjects::check_transform(const Transform& t) {
  for (float v : t.position) {
    if (!std::isfinite(v)) return "a finite position";
  }
  float n2 = 0;
  for (float v : t.rotation) {
    if (!std::isfinite(v)) return "a finite rotation";
    n2 += v * v;
  }
  if (!(n2 > 0.999f && n2 < 1.001f)) return "a unit quaternion";
  if (!(t.scale >= kMinObjectScale && t.scale <= kMaxObjectScale)) return "a scale in [1/64, 64]";
  return {};
}

std::vector<protocol::Difference> SceneObjects::check(const Scene& s,
                                                      const protocol::ObjectCommand& c) {
  std::vector<protocol::Difference> out;
  const ObjectTable& t = s.objects_;
  const bool exists = mesh_of(s, c.object_id) != nullptr;
  if (c.op == ObjectOp::add) {
    if (c.object_id != t.next_id)
      out.push_back(
          {"object_id", std::to_string(t.next_id) + " (the next id)", std::to_string(c.object_id)});
  } else if (!exists) {
    out.push_back({"object_id", "an object of the scene", std::to_string(c.object_id)});
  } else if (c.op == ObjectOp::select && c.object_id == t.active_id) {
    out.push_back(
        {"object_id", "an object that is not the active one", std::to_string(c.object_id)});
  }
  const bool moves = c.op == ObjectOp::add || c.op == ObjectOp::transform ||
                     c.op == ObjectOp::grab || c.op == ObjectOp::duplicate;
  if (moves) {
    if (std::string e = check_transform(c.transform); !e.empty())
      out.push_back({"transform", e, "other"});
  }
  if ((c.op == ObjectOp::add || c.op == ObjectOp::duplicate) && t.next_id == 0xFFFFFFFFu)
    out.push_back({"object_id", "an id left", "none"});
  if (c.vertex_id != protocol::kNoVertex && exists && c.op != ObjectOp::add) {
    const mesh::Mesh& m = *mesh_of(s, c.object_id);
    const mesh::VertexId v(c.vertex_id);
    if (!m.is_live(v)) {
      out.push_back({"vertex_id", std::to_string(c.vertex_id) + " live", "absent"});
    } else {
      const glm::vec3 p = m.position(v);
      const float found[3] = {p.x, p.y, p.z};
      for (int i = 0; i < 3; ++i) {
        if (std::bit_cast<std::uint32_t>(found[i]) !=
            std::bit_cast<std::uint32_t>(c.vertex_position[i])) {
          out.push_back(
              {"vertex_position", float_text(c.vertex_position[i]), float_text(found[i])});
          break;
        }
      }
      if (m.degree(v) != c.vertex_degree)
        out.push_back(
            {"vertex_degree", std::to_string(c.vertex_degree), std::to_string(m.degree(v))});
    }
  }
  return out;
}

ObjectsChange SceneObjects::apply(Scene& s, const protocol::ObjectCommand& c) {
  const ObjectTable& t = s.objects_;
  ObjectsChange to;
  to.active_id = t.active_id;
  to.next_id = t.next_id;
  auto fresh = [&](std::uint32_t id, const Transform& at) {
    SceneObject o;
    o.id = id;
    o.transform = at;
    set_quality(o.mesh, s.state_.quality_edge_length_m);
    return o;
  };
  switch (c.op) {
    case ObjectOp::add:
      to.present.push_back(fresh(c.object_id, c.transform));
      to.active_id = c.object_id;
      to.next_id = c.object_id + 1;
      break;
    case ObjectOp::select:
      to.active_id = c.object_id;
      break;
    case ObjectOp::transform:
    case ObjectOp::grab:
      to.transforms.emplace_back(c.object_id, c.transform);
      break;
    case ObjectOp::duplicate: {
      SceneObject copy = fresh(t.next_id, c.transform);
      if (c.object_id == t.active_id) {
        copy.creation = s.creation_;
        copy.doc = {s.state_.selected_piece, s.state_.drag, s.state_.pipes};
        copy.mesh = s.mesh_;
      } else {
        const SceneObject& from = *t.find(c.object_id);
        copy.creation = from.creation;
        copy.doc = from.doc;
        copy.mesh = from.mesh;
      }
      // A copy is never mid-stroke: its drag and pipe drawing end where they are.
      copy.doc.drag.dragging = false;
      copy.doc.drag.has_selection = false;
      copy.doc.drag.selection = mesh::DragSelection{};
      copy.doc.pipes.drawing = false;
      copy.doc.pipes.active = mesh::PipeEndRef{};
      to.present.push_back(std::move(copy));
      to.active_id = t.next_id;
      to.next_id = t.next_id + 1;
      break;
    }
    case ObjectOp::remove:
      to.absent.push_back(c.object_id);
      if (c.object_id == t.active_id) {
        if (!t.parked.empty()) {
          to.active_id = t.parked.back().id;  // the newest other object
        } else {
          to.present.push_back(fresh(t.next_id, Transform{}));
          to.active_id = t.next_id;
          to.next_id = t.next_id + 1;
        }
      }
      break;
  }
  swap(s, to);
  return to;
}

// ---- bytes and digest -----------------------------------------------------------------

void SceneObjects::encode_object(const SceneObject& o, Bytes& out) {
  const std::size_t at = out.size();
  out.resize(at + 8);
  protocol::Writer w(out);
  SceneObject& x = const_cast<SceneObject&>(o);  // the writer never modifies
  w.u32("object_id", x.id);
  fields::transform_fields(w, x.transform);
  fields::creation_fields(w, x.creation);
  fields::object_document_fields(w, x.doc);
  const std::size_t mesh_at = out.size();
  out.resize(mesh_at + mesh::serialized_size(o.mesh));
  mesh::serialize_to(o.mesh, out.data() + mesh_at);
  put_u64_at(out.data() + at, out.size() - at - 8);
}

std::uint64_t SceneObjects::object_size(const SceneObject& o) {
  fields::HashWriter w;
  SceneObject& x = const_cast<SceneObject&>(o);
  w.u32("object_id", x.id);
  fields::transform_fields(w, x.transform);
  fields::creation_fields(w, x.creation);
  fields::object_document_fields(w, x.doc);
  return 8 + w.size() + mesh::serialized_size(o.mesh);
}

base::Result<SceneObject> SceneObjects::decode_object(std::span<const std::uint8_t> b,
                                                      std::uint64_t at, std::size_t& used) {
  if (b.size() < 8)
    return objects_error(base::ErrorKind::truncated_body, at, "object length", "8",
                         std::to_string(b.size()));
  const std::uint64_t len = protocol::load_u64(b.data());
  if (len > b.size() - 8)
    return objects_error(base::ErrorKind::truncated_body, at, "object", std::to_string(len),
                         std::to_string(b.size() - 8));
  const auto body = b.subspan(8, static_cast<std::size_t>(len));
  protocol::Reader r(body, "scene", at + 8, fields::section_limits());
  SceneObject o;
  r.u32("object_id", o.id);
  fields::transform_fields(r, o.transform);
  fields::creation_fields(r, o.creation);
  fields::object_document_fields(r, o.doc);
  if (!r.ok()) return r.error();
  if (std::string e = check_transform(o.transform); !e.empty())
    return objects_error(base::ErrorKind::bad_value, at + 8, "object transform", e, "other");
  const std::size_t mesh_at = static_cast<std::size_t>(r.offset() - at - 8);
  auto m = mesh::deserialize(body.subspan(mesh_at));
  if (!m) {
    base::Error e = std::move(m).error();
    e.shift_offset(at + 8 + mesh_at);
    e.set_context("scene object mesh");
    return e;
  }
  o.mesh = std::move(m.value());
  if (auto ids = check_object_ids(o, at); !ids) return std::move(ids).error();
  used = static_cast<std::size_t>(8 + len);
  return o;
}

std::uint64_t SceneObjects::object_digest(const SceneObject& o, bool cached) {
  fields::HashWriter w;
  SceneObject& x = const_cast<SceneObject&>(o);
  w.u32("object_id", x.id);
  fields::transform_fields(w, x.transform);
  fields::creation_fields(w, x.creation);
  fields::object_document_fields(w, x.doc);
  w.u64("mesh", cached ? mesh::state_hash(o.mesh) : mesh::full_state_hash(o.mesh));
  return w.digest();
}

namespace {
// The table's header (§8.1), for protocol::Writer and HashWriter.
template <class S>
void table_header(S& w, const ObjectTable& t) {
  std::uint32_t active = t.active_id, next = t.next_id;
  Transform at = t.active_transform;
  w.u32("active_id", active);
  fields::transform_fields(w, at);
  w.u32("next_id", next);
  w.u32("parked", static_cast<std::uint32_t>(t.parked.size()));
}
}  // namespace

std::uint64_t SceneObjects::digest(const Scene& s, bool cached) {
  if (cached && s.objects_digest_) return *s.objects_digest_;
  const ObjectTable& t = s.objects_;
  fields::HashWriter w;
  table_header(w, t);
  for (const SceneObject& o : t.parked) w.u64("object", object_digest(o, cached));
  const std::uint64_t d = w.digest();
  if (cached) s.objects_digest_ = d;
  return d;
}

void SceneObjects::encode(const Scene& s, Bytes& out) {
  const ObjectTable& t = s.objects_;
  protocol::Writer w(out);
  table_header(w, t);
  for (const SceneObject& o : t.parked) encode_object(o, out);
}

namespace {
constexpr std::size_t kObjectsHeaderBytes = 4 + 32 + 4 + 4;
}

std::vector<std::size_t> SceneObjects::entry_offsets(std::span<const std::uint8_t> b) {
  std::vector<std::size_t> cuts;
  if (b.size() < kObjectsHeaderBytes) return cuts;
  const std::uint32_t n = protocol::load_u32(b.data() + 40);
  std::uint64_t at = kObjectsHeaderBytes;
  for (std::uint32_t i = 0; i < n && at + 8 <= b.size(); ++i) {
    cuts.push_back(static_cast<std::size_t>(at));
    const std::uint64_t len = protocol::load_u64(b.data() + at);
    if (len > b.size() - at - 8) break;
    at += 8 + len;
  }
  return cuts;
}

base::Status SceneObjects::decode(std::span<const std::uint8_t> b, std::uint64_t base, Scene& s) {
  protocol::Reader r(b.first(std::min(b.size(), kObjectsHeaderBytes)), "scene", base,
                     fields::section_limits());
  ObjectTable t;
  std::uint32_t n = 0;
  r.u32("active_id", t.active_id);
  fields::transform_fields(r, t.active_transform);
  r.u32("next_id", t.next_id);
  r.u32("parked", n);
  if (!r.ok()) return r.error();
  if (std::string e = check_transform(t.active_transform); !e.empty())
    return objects_error(base::ErrorKind::bad_value, base + 4, "active transform", e, "other");
  if (t.active_id >= t.next_id)
    return objects_error(base::ErrorKind::bad_value, base, "active_id",
                         "< next_id " + std::to_string(t.next_id), std::to_string(t.active_id));
  std::uint64_t at = kObjectsHeaderBytes;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::size_t used = 0;
    auto o = decode_object(b.subspan(static_cast<std::size_t>(at)), base + at, used);
    if (!o) return o.error();
    const std::uint32_t id = o.value().id;
    const std::uint32_t after = t.parked.empty() ? 0 : t.parked.back().id + 1;
    if (id >= t.next_id || id == t.active_id || (!t.parked.empty() && id < after))
      return objects_error(base::ErrorKind::bad_value, base + at + 8, "object_id",
                           "increasing ids < next_id, not the active one", std::to_string(id));
    t.parked.push_back(std::move(o.value()));
    at += used;
  }
  if (at != b.size())
    return objects_error(base::ErrorKind::trailing_bytes, base + at, "objects section", "",
                         std::to_string(b.size() - at));
  if (t.is_default())
    return objects_error(base::ErrorKind::bad_value, base, "objects section",
                         "absent for a scene of one object", "present");
  s.objects_ = std::move(t);
  s.objects_digest_.reset();
  return base::Ok{};
}

}  // namespace imc::replica
