// Canonical bytes and hash of a Scene (docs/scene_format.md). One fields() template per
// section defines the layout for protocol::Writer (encode) and protocol::Reader (decode).
#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <string>

#include <xxhash.h>

#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "protocol/bytes.h"
#include "replica/scene.h"

namespace imc::replica {
namespace {

using protocol::Bytes;

template <class S, class A>
void floats(S& s, const char* field, A& v) {
  for (float& x : v) s.f32(field, x);
}

// protocol::Writer's encoding (the same bytes), streamed into an XXH3 state through a
// stack buffer: hash() re-encodes the modeller section for every command (a drag's
// selection alone is ~800 records), and this way it costs no allocation and no
// out-of-line call per field. XXH3 streaming equals the one-shot hash of the bytes.
class HashWriter {
 public:
  HashWriter() { XXH3_64bits_reset(&state_); }
  void u8(const char*, std::uint8_t v) { put(v, 1); }
  void u16(const char*, std::uint16_t v) { put(v, 2); }
  void u32(const char*, std::uint32_t v) { put(v, 4); }
  void u64(const char*, std::uint64_t v) { put(v, 8); }
  void f32(const char*, float v) { put(std::bit_cast<std::uint32_t>(v), 4); }
  void boolean(const char*, bool v) { put(v ? 1 : 0, 1); }
  template <class E>
  void enumeration(const char*, E v, E /*max*/) {
    put(static_cast<std::uint8_t>(v), 1);
  }
  void string(const char*, const std::string& v) {
    bytes(reinterpret_cast<const std::uint8_t*>(v.data()), v.size());
  }
  void blob(const char*, const std::vector<std::uint8_t>& v) { bytes(v.data(), v.size()); }
  void count(const char*, std::uint32_t n, std::uint32_t /*min_item_bytes*/) { put(n, 4); }

  // The hash and length of everything written.
  std::uint64_t digest() {
    flush();
    return XXH3_64bits_digest(&state_);
  }
  std::uint64_t size() const { return total_ + pos_; }

 private:
  void put(std::uint64_t v, std::size_t n) {
    if (pos_ + n > buf_.size()) flush();
    for (std::size_t i = 0; i < n; ++i) buf_[pos_ + i] = static_cast<std::uint8_t>(v >> (8 * i));
    pos_ += n;
  }
  void bytes(const std::uint8_t* p, std::size_t n) {  // u32 length + bytes
    put(static_cast<std::uint32_t>(n), 4);
    flush();
    if (n != 0) XXH3_64bits_update(&state_, p, n);
    total_ += n;
  }
  void flush() {
    if (pos_ != 0) XXH3_64bits_update(&state_, buf_.data(), pos_);
    total_ += pos_;
    pos_ = 0;
  }
  XXH3_state_t state_;
  std::array<std::uint8_t, 4096> buf_;
  std::size_t pos_ = 0;
  std::uint64_t total_ = 0;
};

inline bool ok(const protocol::Writer&) {
  return true;
}
inline bool ok(const HashWriter&) {
  return true;
}
inline bool ok(const protocol::Reader& r) {
  return r.ok();
}

template <class S, class V>
void glm_vec(S& s, const char* field, V& v) {
  for (int i = 0; i < V::length(); ++i) s.f32(field, v[i]);
}

template <class S, class T, class F>
void list(S& s, const char* field, std::vector<T>& v, std::uint32_t min_item_bytes, F&& item) {
  std::uint32_t n = static_cast<std::uint32_t>(v.size());
  s.count(field, n, min_item_bytes);
  if constexpr (std::is_same_v<S, protocol::Reader>) {
    if (!s.ok()) return;
    v.resize(n);
  }
  for (T& x : v) {
    item(x);
    if constexpr (std::is_same_v<S, protocol::Reader>) {
      if (!s.ok()) return;
    }
  }
}

template <class S>
void creation_fields(S& s, CreationRecord& c) {
  s.enumeration("kind", c.kind, protocol::ModellerKind::blob);
  s.enumeration("shape", c.shape, protocol::BlobShape::imported);
  floats(s, "centre", c.centre);
  s.f32("size_m", c.size_m);
  s.enumeration("mesh_format", c.mesh_format, protocol::MeshFormat::ply);
  s.blob("mesh_bytes", c.mesh_bytes);
  s.string("mesh_name", c.mesh_name);
}

template <class S>
void modeller_fields(S& s, ModellerState& m) {
  s.enumeration("edit_mode", m.edit_mode, protocol::EditMode::paint);
  floats(s, "color", m.color);
  s.f32("cursor_radius_m", m.cursor_radius_m);
  s.f32("quality_edge_length_m", m.quality_edge_length_m);
  s.u32("selected_piece", m.selected_piece);
  s.boolean("in_use", m.in_use);
  s.boolean("debug_mesh", m.debug_mesh);
  DragState& d = m.drag;
  s.boolean("dragging", d.dragging);
  floats(s, "drag_direction", d.direction);
  s.boolean("drag_constrained", d.constrained);
  s.f32("drag_falloff_m", d.falloff_m);
  s.boolean("drag_has_selection", d.has_selection);
  mesh::DragSelection& sel = d.selection;
  s.u32("selection_centre", sel.centre.idx);
  s.f32("selection_radius_m", sel.radius_m);
  s.enumeration("selection_metric", sel.metric, mesh::DistanceMetric::horizontal);
  glm_vec(s, "selection_displacement", sel.displacement);
  // The three parallel vectors travel as one list of records, so they stay parallel.
  std::uint32_t n = static_cast<std::uint32_t>(sel.vertices.size());
  s.count("selection_vertices", n, 20);
  if constexpr (std::is_same_v<S, protocol::Reader>) {
    if (!s.ok()) return;
    sel.vertices.resize(n);
    sel.distances.resize(n);
    sel.start.resize(n);
  }
  for (std::uint32_t i = 0; i < n && ok(s); ++i) {
    s.u32("selection_vertex", sel.vertices[i].idx);
    s.f32("selection_distance", sel.distances[i]);
    glm_vec(s, "selection_start", sel.start[i]);
  }
  PipeState& p = m.pipes;
  list(s, "pipes", p.set.pipes, 64, [&](mesh::Pipe& pipe) {
    list(s, "pipe_centreline", pipe.centreline, 12,
         [&](glm::vec3& c) { glm_vec(s, "pipe_point", c); });
    s.f32("pipe_radius_m", pipe.radius_m);
    glm_vec(s, "pipe_color", pipe.color);
    s.u32("pipe_sides", pipe.sides);
    std::uint32_t front_index = static_cast<std::uint32_t>(pipe.front_index);
    s.u32("pipe_front_index", front_index);
    pipe.front_index = static_cast<std::int32_t>(front_index);
    for (mesh::PipeEnd* e : {&pipe.front, &pipe.back}) {
      list(s, "pipe_end_ring", e->ring, 4,
           [&](mesh::VertexId& v) { s.u32("pipe_ring_vertex", v.idx); });
      glm_vec(s, "pipe_end_frame_x", e->frame_x);
    }
  });
  s.f32("pipe_segment_length_m", p.params.segment_length_m);
  s.f32("pipe_max_turn_rad", p.params.max_turn_rad);
  s.f32("pipe_end_snap_m", p.params.end_snap_m);
  s.u32("pipe_min_sides", p.params.min_sides);
  s.u32("pipe_max_sides", p.params.max_sides);
  s.u32("pipe_max_segments_per_step", p.params.max_segments_per_step);
  s.boolean("pipe_drawing", p.drawing);
  s.u32("pipe_active", p.active.pipe);
  s.enumeration("pipe_active_side", p.active.side, mesh::PipeSide::back);
  ToolSelectorState& t = m.tools;
  s.u32("tool_set", t.tool_set);
  s.u32("tool_selected", t.selected);
  s.u32("tool_highlighted", t.highlighted);
  floats(s, "tool_highlight_color", t.highlight_color);
  InfoScreenState& i = m.info;
  s.string("info_text", i.text);
  floats(s, "info_color", i.color);
  s.u32("info_duration_ms", i.duration_ms);
  s.u64("info_message_seq", i.message_seq);
  s.u32("info_texture_id", i.texture_id);
  s.blob("info_texture_bytes", i.texture_bytes);
  s.boolean("info_fixed", i.fixed);
  // Gallery (MESH_SAVED): written only when not empty, so a session that never saves
  // keeps the bytes (and hashes) it had before the gallery existed; canonical either
  // way, since an empty list is never written and a written one must not be empty.
  std::vector<GalleryEntry>& g = m.gallery;
  if constexpr (std::is_same_v<S, protocol::Reader>) {
    if (!s.ok() || s.remaining() == 0) return;
    const std::uint64_t at = s.offset();
    std::uint32_t n = 0;
    if (!s.count("gallery", n, 12)) return;
    if (n == 0 || n > kGallerySaves) {
      s.fail_at(at, base::ErrorKind::bad_value, "gallery",
                "1.." + std::to_string(kGallerySaves) + " entries", std::to_string(n));
      return;
    }
    g.resize(n);
    for (GalleryEntry& e : g) {
      if (!s.string("gallery_name", e.name) || !s.u64("gallery_seq", e.seq)) return;
    }
  } else {
    if (g.empty()) return;
    std::uint32_t n = static_cast<std::uint32_t>(g.size());
    s.count("gallery", n, 12);
    for (GalleryEntry& e : g) {
      s.string("gallery_name", e.name);
      s.u64("gallery_seq", e.seq);
    }
  }
}

Bytes creation_bytes(const CreationRecord& c) {
  Bytes out;
  protocol::Writer w(out);
  creation_fields(w, const_cast<CreationRecord&>(c));  // Writer never modifies
  return out;
}

Bytes modeller_bytes(const ModellerState& m) {
  Bytes out;
  protocol::Writer w(out);
  modeller_fields(w, const_cast<ModellerState&>(m));
  return out;
}

void put_header(Bytes& out, std::uint64_t seq, bool shut_down, std::uint32_t creation_len,
                std::uint32_t modeller_len) {
  out.insert(out.end(), kSceneMagic, kSceneMagic + 4);
  protocol::put_u32(out, kSceneFormatVersion);
  protocol::put_u64(out, seq);
  protocol::put_u32(out, shut_down ? 1u : 0u);
  protocol::put_u32(out, creation_len);
  protocol::put_u32(out, modeller_len);
}

// The manifest: header, XXH3 of the creation and modeller sections, mesh state hash.
std::uint64_t manifest_hash(const std::uint8_t* header, std::uint64_t creation_hash,
                            std::uint64_t modeller_hash, std::uint64_t mesh_hash) {
  Bytes m(header, header + kSceneHeaderBytes);
  protocol::put_u64(m, creation_hash);
  protocol::put_u64(m, modeller_hash);
  protocol::put_u64(m, mesh_hash);
  return XXH3_64bits(m.data(), m.size());
}

protocol::Limits section_limits() {
  protocol::Limits l;
  l.max_list_items = 0xFFFFFFFFu;  // bounded by the bytes left (count's min_item_bytes)
  l.max_string_bytes = 1u << 20;
  l.max_blob_bytes = 0xFFFFFFFFu;
  return l;
}

base::Error scene_error(base::ErrorKind kind, std::uint64_t offset, std::string field,
                        std::string expected, std::string got) {
  return base::Error{
      kind,          "scene", base::at_offset(offset), std::move(field), std::move(expected),
      std::move(got)};
}

struct Sections {
  std::uint64_t seq = 0;
  bool shut_down = false;
  std::span<const std::uint8_t> header, creation, modeller, mesh;
  std::size_t creation_at = 0, modeller_at = 0, mesh_at = 0;
};

base::Result<Sections> split(std::span<const std::uint8_t> b) {
  using base::ErrorKind;
  if (b.size() < kSceneHeaderBytes) {
    return scene_error(ErrorKind::truncated_header, 0, "scene header",
                       std::to_string(kSceneHeaderBytes), std::to_string(b.size()));
  }
  if (std::memcmp(b.data(), kSceneMagic, 4) != 0) {
    return scene_error(ErrorKind::bad_value, 0, "magic", "IMSC",
                       protocol::hex64(protocol::load_u32(b.data())));
  }
  const std::uint32_t version = protocol::load_u32(b.data() + 4);
  if (version != kSceneFormatVersion) {
    return scene_error(ErrorKind::bad_version, 4, "scene format version",
                       std::to_string(kSceneFormatVersion), std::to_string(version));
  }
  Sections s;
  s.seq = protocol::load_u64(b.data() + 8);
  const std::uint32_t flags = protocol::load_u32(b.data() + 16);
  if (flags > 1)
    return scene_error(ErrorKind::bad_value, 16, "flags", "0 or 1", std::to_string(flags));
  s.shut_down = flags == 1;
  const std::uint64_t creation_len = protocol::load_u32(b.data() + 20);
  const std::uint64_t modeller_len = protocol::load_u32(b.data() + 24);
  if (kSceneHeaderBytes + creation_len + modeller_len > b.size()) {
    return scene_error(ErrorKind::size_mismatch, 20, "section sizes",
                       std::to_string(kSceneHeaderBytes + creation_len + modeller_len),
                       std::to_string(b.size()));
  }
  s.header = b.subspan(0, kSceneHeaderBytes);
  s.creation_at = kSceneHeaderBytes;
  s.creation = b.subspan(s.creation_at, creation_len);
  s.modeller_at = s.creation_at + creation_len;
  s.modeller = b.subspan(s.modeller_at, modeller_len);
  s.mesh_at = s.modeller_at + modeller_len;
  s.mesh = b.subspan(s.mesh_at);
  return s;
}

// Every id the modeller state holds must name a live mesh element, so a corrupt
// snapshot can never make a later command index out of range.
base::Status check_ids(const ModellerState& m, const mesh::Mesh& mesh, std::size_t at) {
  const std::uint32_t slots = mesh.vertex_slots();
  auto bad = [&](const std::string& field, std::uint32_t id) {
    return scene_error(base::ErrorKind::bad_value, at, field,
                       "a vertex id < " + std::to_string(slots), std::to_string(id));
  };
  const mesh::DragSelection& sel = m.drag.selection;
  // The centre may have been collapsed away during the drag: in range is enough.
  if (sel.centre.is_valid() && sel.centre.idx >= slots)
    return bad("selection_centre", sel.centre.idx);
  for (mesh::VertexId v : sel.vertices) {
    if (v.idx >= slots) return bad("selection_vertex", v.idx);
  }
  for (const mesh::Pipe& p : m.pipes.set.pipes) {
    for (const mesh::PipeEnd* e : {&p.front, &p.back}) {
      for (mesh::VertexId v : e->ring) {
        if (v.idx >= slots) return bad("pipe_ring_vertex", v.idx);
      }
    }
  }
  if (m.pipes.drawing && m.pipes.active.pipe >= m.pipes.set.pipes.size()) {
    return scene_error(base::ErrorKind::bad_value, at, "pipe_active",
                       "< " + std::to_string(m.pipes.set.pipes.size()),
                       std::to_string(m.pipes.active.pipe));
  }
  return base::Ok{};
}

// The mesh decoder's own error, its offset counted from the start of the scene bytes:
// "scene mesh at offset 1234: truncated body: need 20 bytes for vertices, 3 left".
base::Error mesh_error(base::Error e, std::size_t mesh_at) {
  e.shift_offset(mesh_at);
  e.set_context("scene mesh");
  return e;
}

}  // namespace

struct SceneCodec {
  static std::uint64_t hash(const Scene& s, bool cached) {
    Bytes header;
    std::uint64_t modeller_hash = 0, modeller_len = 0;
    if (cached) {
      HashWriter w;
      modeller_fields(w, const_cast<ModellerState&>(s.state_));  // the writer never modifies
      modeller_hash = w.digest();
      modeller_len = w.size();
    } else {  // through protocol::Writer, so full_hash() cross-checks HashWriter
      const Bytes m = modeller_bytes(s.state_);
      modeller_hash = XXH3_64bits(m.data(), m.size());
      modeller_len = m.size();
    }
    std::uint64_t creation_hash = 0;
    std::uint32_t creation_len = 0;
    if (cached) {
      creation_hash = s.creation_hash();
      creation_len = static_cast<std::uint32_t>(creation_bytes_len(s.creation_));
    } else {
      const Bytes c = creation_bytes(s.creation_);
      creation_hash = XXH3_64bits(c.data(), c.size());
      creation_len = static_cast<std::uint32_t>(c.size());
    }
    put_header(header, s.last_seq_, s.shut_down_, creation_len,
               static_cast<std::uint32_t>(modeller_len));
    const std::uint64_t mesh_hash =
        cached ? mesh::state_hash(s.mesh_) : mesh::full_state_hash(s.mesh_);
    return manifest_hash(header.data(), creation_hash, modeller_hash, mesh_hash);
  }

  static std::size_t creation_bytes_len(const CreationRecord& c) {
    return 1 + 1 + 12 + 4 + 1 + 4 + c.mesh_bytes.size() + 4 + c.mesh_name.size();
  }
};

std::uint64_t Scene::creation_hash() const {
  if (!creation_hash_) {
    const Bytes c = creation_bytes(creation_);
    creation_hash_ = XXH3_64bits(c.data(), c.size());
  }
  return *creation_hash_;
}

std::uint64_t Scene::hash() const {
  if (!hash_cache_ || hash_revision_ != mesh_.revision()) {
    hash_cache_ = SceneCodec::hash(*this, true);
    hash_revision_ = mesh_.revision();
  }
  return *hash_cache_;
}
std::uint64_t Scene::full_hash() const {
  return SceneCodec::hash(*this, false);
}

std::vector<std::uint8_t> Scene::to_bytes() const {
  Bytes out;
  to_bytes_into(out);
  return out;
}

void Scene::to_bytes_into(std::vector<std::uint8_t>& out) const {
  const Bytes c = creation_bytes(creation_);
  const Bytes m = modeller_bytes(state_);
  out.clear();
  out.reserve(kSceneHeaderBytes + c.size() + m.size() + mesh::serialized_size(mesh_));
  put_header(out, last_seq_, shut_down_, static_cast<std::uint32_t>(c.size()),
             static_cast<std::uint32_t>(m.size()));
  out.insert(out.end(), c.begin(), c.end());
  out.insert(out.end(), m.begin(), m.end());
  const std::size_t mesh_at = out.size();
  out.resize(mesh_at + mesh::serialized_size(mesh_));  // the mesh is written in place
  mesh::serialize_to(mesh_, out.data() + mesh_at);
}

std::vector<std::size_t> Scene::section_offsets(std::span<const std::uint8_t> b) {
  std::vector<std::size_t> cuts;
  if (b.size() < kSceneHeaderBytes) return cuts;
  const std::uint64_t mesh_at = kSceneHeaderBytes +
                                std::uint64_t{protocol::load_u32(b.data() + 20)} +
                                protocol::load_u32(b.data() + 24);
  cuts.push_back(static_cast<std::size_t>(std::min<std::uint64_t>(mesh_at, b.size())));
  if (mesh_at + mesh::kHeaderBytes > b.size()) return cuts;
  const std::uint8_t* h = b.data() + mesh_at;
  const std::uint64_t sizes[3] = {mesh::kVertexBytes, mesh::kHalfEdgeBytes, mesh::kFaceBytes};
  std::uint64_t at = mesh_at + mesh::kHeaderBytes;
  cuts.push_back(static_cast<std::size_t>(at));
  for (int s = 0; s < 3; ++s) {
    at += sizes[s] * protocol::load_u32(h + 32 + 4 * s);
    if (at >= b.size()) break;
    cuts.push_back(static_cast<std::size_t>(at));
  }
  return cuts;
}

base::Result<Scene> Scene::from_bytes(std::span<const std::uint8_t> bytes) {
  return from_bytes(bytes, Scene{});
}

base::Result<Scene> Scene::from_bytes(std::span<const std::uint8_t> bytes, Scene&& spare) {
  mesh::Mesh spare_mesh = std::move(spare.mesh_);
  spare = Scene{};
  auto parts = split(bytes);
  if (!parts) return parts.error();
  const Sections& s = parts.value();
  Scene scene;
  scene.last_seq_ = s.seq;
  scene.shut_down_ = s.shut_down;
  {
    protocol::Reader r(s.creation, "scene", s.creation_at, section_limits());
    creation_fields(r, scene.creation_);
    if (r.ok()) r.expect_end("creation section");
    if (!r.ok()) return r.error();
  }
  {
    protocol::Reader r(s.modeller, "scene", s.modeller_at, section_limits());
    modeller_fields(r, scene.state_);
    if (r.ok()) r.expect_end("modeller section");
    if (!r.ok()) return r.error();
  }
  auto m = mesh::deserialize(s.mesh, std::move(spare_mesh));
  if (!m) return mesh_error(std::move(m).error(), s.mesh_at);
  scene.mesh_ = std::move(m.value());
  if (auto ids = check_ids(scene.state_, scene.mesh_, s.modeller_at); !ids) return ids.error();
  return scene;
}

base::Result<std::uint64_t> Scene::hash_of_bytes(std::span<const std::uint8_t> bytes) {
  auto parts = split(bytes);
  if (!parts) return parts.error();
  const Sections& s = parts.value();
  auto mesh_hash = mesh::hash_of_bytes(s.mesh);
  if (!mesh_hash) return mesh_error(std::move(mesh_hash).error(), s.mesh_at);
  return manifest_hash(s.header.data(), XXH3_64bits(s.creation.data(), s.creation.size()),
                       XXH3_64bits(s.modeller.data(), s.modeller.size()), mesh_hash.value());
}

}  // namespace imc::replica
