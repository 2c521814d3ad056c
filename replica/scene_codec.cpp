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
#include "replica/scene_fields.h"
#include "replica/scene_objects.h"

namespace imc::replica {
namespace {

using protocol::Bytes;
using namespace fields;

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

// The 28-byte header of version 1: what the manifest hashes, whatever version the
// bytes are (a version 2 header continues with the history section's length).
void put_header(Bytes& out, std::uint64_t seq, bool shut_down, std::uint32_t creation_len,
                std::uint32_t modeller_len, std::uint32_t version = 1) {
  out.insert(out.end(), kSceneMagic, kSceneMagic + 4);
  protocol::put_u32(out, version);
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

base::Error scene_error(base::ErrorKind kind, std::uint64_t offset, std::string field,
                        std::string expected, std::string got) {
  return base::Error{
      kind,          "scene", base::at_offset(offset), std::move(field), std::move(expected),
      std::move(got)};
}

struct Sections {
  std::uint32_t version = 1;
  std::uint64_t seq = 0;
  bool shut_down = false;
  std::array<std::uint8_t, kSceneHeaderBytes> header{};  // as version 1 (the manifest's)
  std::span<const std::uint8_t> creation, modeller, mesh, history, objects;
  std::size_t creation_at = 0, modeller_at = 0, mesh_at = 0, history_at = 0, objects_at = 0;
};

std::size_t header_bytes_of(std::uint32_t version) {
  return version == 1                     ? kSceneHeaderBytes
         : version == kSceneFormatHistory ? kSceneHeaderBytesV2
                                          : kSceneHeaderBytesV3;
}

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
  if (version < 1 || version > kSceneFormatVersion) {
    return scene_error(ErrorKind::bad_version, 4, "scene format version",
                       "1.." + std::to_string(kSceneFormatVersion), std::to_string(version));
  }
  const std::size_t header_bytes = header_bytes_of(version);
  if (b.size() < header_bytes) {
    return scene_error(ErrorKind::truncated_header, 0, "scene header", std::to_string(header_bytes),
                       std::to_string(b.size()));
  }
  Sections s;
  s.version = version;
  s.seq = protocol::load_u64(b.data() + 8);
  const std::uint32_t flags = protocol::load_u32(b.data() + 16);
  if (flags > 1)
    return scene_error(ErrorKind::bad_value, 16, "flags", "0 or 1", std::to_string(flags));
  s.shut_down = flags == 1;
  const std::uint64_t creation_len = protocol::load_u32(b.data() + 20);
  const std::uint64_t modeller_len = protocol::load_u32(b.data() + 24);
  const std::uint64_t history_len = version == 1 ? 0 : protocol::load_u64(b.data() + 28);
  const std::uint64_t objects_len = version < 3 ? 0 : protocol::load_u64(b.data() + 36);
  if (header_bytes + creation_len + modeller_len > b.size() ||
      history_len > b.size() - header_bytes - creation_len - modeller_len ||
      objects_len > b.size() - header_bytes - creation_len - modeller_len - history_len) {
    return scene_error(
        ErrorKind::size_mismatch, 20, "section sizes",
        std::to_string(header_bytes + creation_len + modeller_len + history_len + objects_len),
        std::to_string(b.size()));
  }
  std::copy(b.begin(), b.begin() + kSceneHeaderBytes, s.header.begin());
  s.header[4] = 1;  // the manifest's header is version 1's
  s.header[5] = s.header[6] = s.header[7] = 0;
  s.creation_at = header_bytes;
  s.creation = b.subspan(s.creation_at, creation_len);
  s.modeller_at = s.creation_at + creation_len;
  s.modeller = b.subspan(s.modeller_at, modeller_len);
  s.mesh_at = s.modeller_at + modeller_len;
  s.objects_at = static_cast<std::size_t>(b.size() - objects_len);
  s.history_at = static_cast<std::size_t>(s.objects_at - history_len);
  s.mesh = b.subspan(s.mesh_at, s.history_at - s.mesh_at);
  s.history = b.subspan(s.history_at, static_cast<std::size_t>(history_len));
  s.objects = b.subspan(s.objects_at);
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
  // The content hash (version 1's manifest).
  static std::uint64_t content(const Scene& s, bool cached) {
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
    const std::uint64_t v1 = manifest_hash(header.data(), creation_hash, modeller_hash, mesh_hash);
    return with_objects(s, v1, cached);
  }

  // Scene mode (§8.2): XXH3-64 of (the version 1 manifest hash, the objects digest)
  // when the Scene has more than its one default object.
  static std::uint64_t with_objects(const Scene& s, std::uint64_t v1, bool cached) {
    if (s.objects_.is_default()) return v1;
    return pair_hash(v1, SceneObjects::digest(s, cached));
  }

  static std::uint64_t pair_hash(std::uint64_t a, std::uint64_t b) {
    std::uint8_t m[16];
    for (int i = 0; i < 8; ++i) m[i] = static_cast<std::uint8_t>(a >> (8 * i));
    for (int i = 0; i < 8; ++i) m[8 + i] = static_cast<std::uint8_t>(b >> (8 * i));
    return XXH3_64bits(m, sizeof m);
  }

  static std::size_t creation_bytes_len(const CreationRecord& c) {
    return 1 + 1 + 12 + 4 + 1 + 4 + c.mesh_bytes.size() + 4 + c.mesh_name.size();
  }

  // The Scene hash from the content hash and the history.
  static std::uint64_t with_history(const Scene& s, std::uint64_t content, bool cached) {
    if (s.history_.is_empty()) return content;
    return pair_hash(content, s.history_.digest(s, cached));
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
    hash_cache_ = SceneCodec::with_history(*this, SceneCodec::content(*this, true), true);
    hash_revision_ = mesh_.revision();
  }
  return *hash_cache_;
}
std::uint64_t Scene::full_hash() const {
  return SceneCodec::with_history(*this, SceneCodec::content(*this, false), false);
}
std::uint64_t Scene::content_hash() const {
  return SceneCodec::content(*this, true);
}
std::uint64_t Scene::document_hash() const {
  HashWriter w;
  DocumentState doc = document_of(state_);
  document_fields(w, doc);
  std::uint8_t m[24];
  const std::uint64_t parts[3] = {creation_hash(), w.digest(), mesh::state_hash(mesh_)};
  for (int p = 0; p < 3; ++p) {
    for (int i = 0; i < 8; ++i) m[8 * p + i] = static_cast<std::uint8_t>(parts[p] >> (8 * i));
  }
  return SceneCodec::with_objects(*this, XXH3_64bits(m, sizeof m), true);
}

std::vector<std::uint8_t> Scene::to_bytes() const {
  Bytes out;
  to_bytes_into(out);
  return out;
}

void Scene::to_bytes_into(std::vector<std::uint8_t>& out) const {
  const Bytes c = creation_bytes(creation_);
  const Bytes m = modeller_bytes(state_);
  const bool history = !history_.is_empty();
  const bool objects = !objects_.is_default();
  const std::uint32_t version = objects ? kSceneFormatVersion : history ? kSceneFormatHistory : 1;
  const std::size_t header = header_bytes_of(version);
  out.clear();
  out.reserve(header + c.size() + m.size() + mesh::serialized_size(mesh_) +
              (history ? history_.bytes() + 64 : 0));
  put_header(out, last_seq_, shut_down_, static_cast<std::uint32_t>(c.size()),
             static_cast<std::uint32_t>(m.size()), version);
  if (version >= kSceneFormatHistory) protocol::put_u64(out, 0);  // lengths, filled in below
  if (version >= kSceneFormatVersion) protocol::put_u64(out, 0);
  out.insert(out.end(), c.begin(), c.end());
  out.insert(out.end(), m.begin(), m.end());
  const std::size_t mesh_at = out.size();
  out.resize(mesh_at + mesh::serialized_size(mesh_));  // the mesh is written in place
  mesh::serialize_to(mesh_, out.data() + mesh_at);
  auto section = [&](std::size_t length_at, auto&& write) {
    const std::size_t at = out.size();
    write();
    const std::uint64_t len = out.size() - at;
    for (int i = 0; i < 8; ++i) out[length_at + i] = static_cast<std::uint8_t>(len >> (8 * i));
  };
  if (history) section(kSceneHeaderBytes, [&] { history_.encode(*this, out); });
  if (objects) section(kSceneHeaderBytesV2, [&] { SceneObjects::encode(*this, out); });
}

namespace {

// What a section of the canonical bytes holds (the snapshot's record layouts).
enum class SectionKind : std::uint8_t { other, vertices, halfedges, faces, free_lists };
struct TaggedCut {
  std::size_t at;
  SectionKind kind;
};

std::vector<TaggedCut> tagged_sections(std::span<const std::uint8_t> b) {
  std::vector<TaggedCut> cuts;
  if (b.size() < kSceneHeaderBytes) return cuts;
  const std::uint32_t version = protocol::load_u32(b.data() + 4);
  const bool v2 = version >= kSceneFormatHistory && version <= kSceneFormatVersion &&
                  b.size() >= header_bytes_of(version);
  const bool v3 = v2 && version == kSceneFormatVersion;
  const std::uint64_t objects_len = v3 ? protocol::load_u64(b.data() + kSceneHeaderBytesV2) : 0;
  const std::uint64_t objects_at = objects_len <= b.size() ? b.size() - objects_len : b.size();
  const std::uint64_t history_len = v2 ? protocol::load_u64(b.data() + kSceneHeaderBytes) : 0;
  const std::uint64_t end = history_len <= objects_at ? objects_at - history_len : objects_at;
  const std::uint64_t mesh_at = (v2 ? header_bytes_of(version) : kSceneHeaderBytes) +
                                std::uint64_t{protocol::load_u32(b.data() + 20)} +
                                protocol::load_u32(b.data() + 24);
  cuts.push_back(
      {static_cast<std::size_t>(std::min<std::uint64_t>(mesh_at, end)), SectionKind::other});
  if (mesh_at + mesh::kHeaderBytes <= end) {
    const std::uint8_t* h = b.data() + mesh_at;
    const std::uint64_t sizes[3] = {mesh::kVertexBytes, mesh::kHalfEdgeBytes, mesh::kFaceBytes};
    const SectionKind kinds[4] = {SectionKind::vertices, SectionKind::halfedges, SectionKind::faces,
                                  SectionKind::free_lists};
    std::uint64_t at = mesh_at + mesh::kHeaderBytes;
    cuts.push_back({static_cast<std::size_t>(at), kinds[0]});
    for (int s = 0; s < 3; ++s) {
      at += sizes[s] * protocol::load_u32(h + 32 + 4 * s);
      if (at >= end) break;
      cuts.push_back({static_cast<std::size_t>(at), kinds[s + 1]});
    }
  }
  if (v2 && history_len > 0 && end < objects_at) {  // the history and each of its edits
    cuts.push_back({static_cast<std::size_t>(end), SectionKind::other});
    const std::size_t base = static_cast<std::size_t>(end);
    const auto section = b.subspan(base, static_cast<std::size_t>(objects_at - end));
    for (std::size_t o : UndoHistory::entry_offsets(section))
      cuts.push_back({base + o, SectionKind::other});
  }
  if (v3 && objects_len > 0 && objects_at < b.size()) {  // the objects and each of them
    cuts.push_back({static_cast<std::size_t>(objects_at), SectionKind::other});
    const std::size_t base = static_cast<std::size_t>(objects_at);
    for (std::size_t o : SceneObjects::entry_offsets(b.subspan(base)))
      cuts.push_back({base + o, SectionKind::other});
  }
  return cuts;
}

}  // namespace

std::vector<std::size_t> Scene::section_offsets(std::span<const std::uint8_t> b) {
  std::vector<std::size_t> out;
  for (const TaggedCut& c : tagged_sections(b)) out.push_back(c.at);
  return out;
}

namespace {

using protocol::ColumnOp;
using protocol::SnapshotColumn;

// The mesh records' fields (docs/mesh_format.md) as snapshot columns: ids that follow
// their slot (next, prev, mate: a face's half-edges are neighbours) against the index,
// ids that count up with the record (origin, face, outgoing half-edge, free lists) and
// the floats (their sign/exponent bytes repeat, neighbours are close) against the
// previous record. Chosen by size on the benchmark sphere (bench/replica_apply_bench.cpp
// BM_SnapshotEncode): 6.4 B/face; positions plain 6.9, XOR 6.9; origin plain 9.3.
std::vector<SnapshotColumn> vertex_columns() {
  const SnapshotColumn pos{4, ColumnOp::delta};
  const SnapshotColumn attr{4, ColumnOp::delta};
  return {pos,
          pos,
          pos,
          attr,
          attr,
          attr,
          attr,
          attr,
          attr,
          {4, ColumnOp::delta},
          {1, ColumnOp::plain}};
}
std::vector<SnapshotColumn> halfedge_columns() {
  return {{4, ColumnOp::delta},       {4, ColumnOp::delta_index}, {4, ColumnOp::delta_index},
          {4, ColumnOp::delta_index}, {4, ColumnOp::delta},       {1, ColumnOp::plain}};
}

}  // namespace

std::vector<protocol::SnapshotSection> Scene::snapshot_sections(std::span<const std::uint8_t> b) {
  std::vector<protocol::SnapshotSection> out;
  for (const TaggedCut& c : tagged_sections(b)) {
    out.push_back({c.at, {}});
    switch (c.kind) {
      case SectionKind::other:
        break;
      case SectionKind::vertices:
        out.back().columns = vertex_columns();
        break;
      case SectionKind::halfedges:
        out.back().columns = halfedge_columns();
        break;
      case SectionKind::faces:
        out.back().columns = {{4, ColumnOp::delta}, {1, ColumnOp::plain}};
        break;
      case SectionKind::free_lists:
        out.back().columns = {{4, ColumnOp::delta}};
        break;
    }
  }
  return out;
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
    protocol::Reader r(s.creation, "scene", s.creation_at, fields::section_limits());
    creation_fields(r, scene.creation_);
    if (r.ok()) r.expect_end("creation section");
    if (!r.ok()) return r.error();
  }
  {
    protocol::Reader r(s.modeller, "scene", s.modeller_at, fields::section_limits());
    modeller_fields(r, scene.state_);
    if (r.ok()) r.expect_end("modeller section");
    if (!r.ok()) return r.error();
  }
  auto m = mesh::deserialize(s.mesh, std::move(spare_mesh));
  if (!m) return mesh_error(std::move(m).error(), s.mesh_at);
  scene.mesh_ = std::move(m.value());
  if (auto ids = check_ids(scene.state_, scene.mesh_, s.modeller_at); !ids) return ids.error();
  if (s.version == kSceneFormatHistory ||
      (s.version == kSceneFormatVersion && !s.history.empty())) {
    if (auto h = UndoHistory::decode(s.history, s.history_at, scene); !h) return h.error();
    if (scene.history_.is_empty()) {  // canonical: an empty history is not written
      return scene_error(base::ErrorKind::bad_value, 4, "scene format version",
                         "1 for a scene without undo history", "2");
    }
  }
  if (s.version == kSceneFormatVersion) {
    if (auto o = SceneObjects::decode(s.objects, s.objects_at, scene); !o) return o.error();
  }
  return scene;
}

base::Result<std::uint64_t> Scene::hash_of_bytes(std::span<const std::uint8_t> bytes) {
  auto parts = split(bytes);
  if (!parts) return parts.error();
  const Sections& s = parts.value();
  if (s.version != 1) {  // the history's and objects' digests need their contents decoded
    auto scene = from_bytes(bytes);
    if (!scene) return scene.error();
    return scene.value().hash();
  }
  auto mesh_hash = mesh::hash_of_bytes(s.mesh);
  if (!mesh_hash) return mesh_error(std::move(mesh_hash).error(), s.mesh_at);
  return manifest_hash(s.header.data(), XXH3_64bits(s.creation.data(), s.creation.size()),
                       XXH3_64bits(s.modeller.data(), s.modeller.size()), mesh_hash.value());
}

}  // namespace imc::replica
