// The one definition of the Scene's section layouts (docs/scene_format.md), shared by
// the Scene codec (replica/scene_codec.cpp) and the undo history codec
// (replica/undo_codec.cpp): one fields() template per section for protocol::Writer
// (encode), protocol::Reader (decode) and HashWriter (hash). Internal to replica/;
// replicated path.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <xxhash.h>

#include "protocol/bytes.h"
#include "replica/scene_state.h"

namespace imc::replica::fields {

// The Reader limits of every section: lists are bounded by the bytes left (a count's
// min_item_bytes), strings by 1 MiB, blobs by the section.
inline protocol::Limits section_limits() {
  protocol::Limits l;
  l.max_list_items = 0xFFFFFFFFu;
  l.max_string_bytes = 1u << 20;
  l.max_blob_bytes = 0xFFFFFFFFu;
  return l;
}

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
  s.enumeration("mesh_format", c.mesh_format, protocol::MeshFormat::ply_room);
  s.blob("mesh_bytes", c.mesh_bytes);
  s.string("mesh_name", c.mesh_name);
}

template <class S>
void drag_fields(S& s, DragState& d) {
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
}

template <class S>
void pipe_fields(S& s, PipeState& p) {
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
  drag_fields(s, m.drag);
  pipe_fields(s, m.pipes);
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

// The document fields (DocumentState) as undo history entries hold them
// (docs/scene_format.md §7.2): the same encodings as in the modeller section.
template <class S>
void document_fields(S& s, DocumentState& d) {
  floats(s, "color", d.color);
  s.f32("quality_edge_length_m", d.quality_edge_length_m);
  s.u32("selected_piece", d.selected_piece);
  drag_fields(s, d.drag);
  pipe_fields(s, d.pipes);
}

// Scene mode (docs/scene_format.md §8): an object's transform and document.
template <class S>
void transform_fields(S& s, Transform& t) {
  floats(s, "object_position", t.position);
  floats(s, "object_rotation", t.rotation);
  s.f32("object_scale", t.scale);
}

template <class S>
void object_document_fields(S& s, ObjectDocument& d) {
  s.u32("selected_piece", d.selected_piece);
  drag_fields(s, d.drag);
  pipe_fields(s, d.pipes);
}

}  // namespace imc::replica::fields
