// The modeller state of a Scene: everything besides the mesh that later commands read
// (active modeller and how it was created, edit mode, colour, cursor radius, drag
// selection, pipes, tool selector, info screen, flags), and the part of it that undo
// restores (DocumentState). Plain values, single-threaded.
// Replicated state: all of it is in the Scene's canonical bytes and hash
// (docs/scene_format.md); change it only through Scene::apply.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.h"
#include "mesh/modelling.h"
#include "mesh/pipes.h"
#include "protocol/command.h"

namespace imc::replica {

using protocol::Rgba;
using protocol::Transform;
using protocol::Vec3;

inline constexpr std::uint32_t kNoTool = 0xFFFFFFFFu;

// How the current modeller was created: what RESET rebuilds. Kept apart from the rest
// of the modeller state because an imported mesh's file bytes can be large; its hash
// is cached and only recomputed by CREATE / LOAD_MESH.
struct CreationRecord {
  protocol::ModellerKind kind = protocol::ModellerKind::landscape;
  protocol::BlobShape shape = protocol::BlobShape::none;
  Vec3 centre{};
  float size_m = 0;
  protocol::MeshFormat mesh_format = protocol::MeshFormat::none;
  protocol::Bytes mesh_bytes;  // imported / loaded file, inline
  std::string mesh_name;       // LOAD_MESH name or CREATE mesh_reference
  bool operator==(const CreationRecord&) const = default;
};

struct DragState {
  bool dragging = false;          // SET_DRAGGING / a drag between begin and end
  Vec3 direction{0, 1, 0};        // SET_DRAGGING_PARAMS
  bool constrained = false;       // landscapes: displacement along `direction` only
  float falloff_m = 0;            // 0 = the cursor radius
  bool has_selection = false;     // between ACTION begin and end
  mesh::DragSelection selection;  // mesh/modelling.h, replicated field by field
  bool operator==(const DragState&) const = default;
};

// The pipe modeller (mesh/pipes.h): the pipes, the tool parameters, and the end a
// stroke is drawing from (between ACTION begin and end).
struct PipeState {
  mesh::PipeSet set;
  mesh::PipeParams params;
  bool drawing = false;
  mesh::PipeEndRef active;
  bool operator==(const PipeState&) const = default;
};

struct ToolSelectorState {
  std::uint32_t tool_set = 0;
  std::uint32_t selected = kNoTool;
  std::uint32_t highlighted = kNoTool;
  Rgba highlight_color{};
  bool operator==(const ToolSelectorState&) const = default;
};

// The renderer fades a message by its own clock from when it first shows `message_seq`;
// the state only holds the duration (DESIGN.md §4: no wall time in apply).
struct InfoScreenState {
  std::string text;
  Rgba color{1, 1, 1, 1};
  std::uint32_t duration_ms = 0;  // 0 = until replaced
  std::uint64_t message_seq = 0;  // seq of the command that set the message
  std::uint32_t texture_id = 0;
  protocol::Bytes texture_bytes;
  bool fixed = false;  // while fixed, MESSAGE and TEXTURE do not replace it
  bool operator==(const InfoScreenState&) const = default;
};

// The gallery of saved meshes (MESH_SAVED): the names of the last kGallerySaves saves,
// newest first, each with the seq of its command, which identifies the save (names may
// repeat). The thumbnails are not state: each program renders its own mesh as the
// command applies (docs/render.md "How the programs use it").
inline constexpr std::size_t kGallerySaves = 5;
struct GalleryEntry {
  std::string name;
  std::uint64_t seq = 0;
  bool operator==(const GalleryEntry&) const = default;
};

struct ModellerState {
  protocol::EditMode edit_mode = protocol::EditMode::drag;
  Rgba color{0.8f, 0.8f, 0.8f, 1.0f};
  float cursor_radius_m = 0.15f;
  float quality_edge_length_m = 0.04f;
  std::uint32_t selected_piece = 0;
  bool in_use = false;
  bool debug_mesh = false;
  DragState drag;
  PipeState pipes;
  ToolSelectorState tools;
  InfoScreenState info;
  std::vector<GalleryEntry> gallery;  // newest first, at most kGallerySaves
  bool operator==(const ModellerState&) const = default;
};

// The document fields of the modeller state: what UNDO and REDO restore together with
// the mesh and the creation record (docs/architecture.md §5 "Undo and redo"). The rest
// (edit mode, cursor radius, in use, debug mesh, tool selector, info screen, gallery)
// is the session's and stays as it is.
struct DocumentState {
  Rgba color{};
  float quality_edge_length_m = 0;
  std::uint32_t selected_piece = 0;
  DragState drag;
  PipeState pipes;
  bool operator==(const DocumentState&) const = default;
};

[[nodiscard]] inline DocumentState document_of(const ModellerState& m) {
  return DocumentState{m.color, m.quality_edge_length_m, m.selected_piece, m.drag, m.pipes};
}
// Exchanges the document fields of `m` with `d`.
inline void swap_document(ModellerState& m, DocumentState& d) {
  std::swap(m.color, d.color);
  std::swap(m.quality_edge_length_m, d.quality_edge_length_m);
  std::swap(m.selected_piece, d.selected_piece);
  std::swap(m.drag, d.drag);
  std::swap(m.pipes, d.pipes);
}

}  // namespace imc::replica

namespace imc::replica {

// Scene mode (docs/architecture.md §5 "Scene objects"): what an object keeps of the
// modeller state while another one is active (colour, quality and the session's fields
// stay with the Scene).
struct ObjectDocument {
  std::uint32_t selected_piece = 0;
  DragState drag;
  PipeState pipes;
  bool operator==(const ObjectDocument&) const = default;
};

// An object that is not the active one: its id, where it stands, how it was made, its
// document and its mesh (in its own frame).
struct SceneObject {
  std::uint32_t id = 0;
  Transform transform;
  CreationRecord creation;
  ObjectDocument doc;
  mesh::Mesh mesh;
};

// The objects of a Scene besides the active one (whose mesh, creation record and
// document fields are the Scene's own): the active object's id and transform, the id
// the next new object gets, and the others ("parked"), by increasing id. The default
// (one object, id 0, identity transform, no others) is what a Scene before scene mode
// is, and writes the bytes and hash it always had (docs/scene_format.md §8).
struct ObjectTable {
  std::uint32_t active_id = 0;
  Transform active_transform;
  std::uint32_t next_id = 1;
  std::vector<SceneObject> parked;
  [[nodiscard]] bool is_default() const {
    return active_id == 0 && active_transform == Transform{} && next_id == 1 && parked.empty();
  }
  [[nodiscard]] const SceneObject* find(std::uint32_t id) const {
    for (const SceneObject& o : parked) {
      if (o.id == id) return &o;
    }
    return nullptr;
  }
};

// The other side of an object edit (undo_history.h): swapped with the Scene's, it turns
// the Scene into that side and keeps the side it was on (replica/scene_objects.cpp).
struct ObjectsChange {
  std::uint32_t active_id = 0;  // the active object on the other side
  std::uint32_t next_id = 1;
  std::vector<std::pair<std::uint32_t, Transform>> transforms;  // their transforms there
  std::vector<SceneObject> present;   // objects the other side has and this one lacks
  std::vector<std::uint32_t> absent;  // ids this side has and the other lacks
};

}  // namespace imc::replica
