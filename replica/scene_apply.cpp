// Scene::apply: validation, then one handler per replicated command (DESIGN.md §1, §4),
// inside the undo history's edit grouping (undo_history.h). The modelling commands that
// build or edit the mesh live in scene_modelling.cpp.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "replica/scene.h"
#include "replica/scene_modelling.h"
#include "replica/scene_objects.h"

namespace imc::replica {

// How long UNDO and REDO show what they did on the info screen.
inline constexpr std::uint32_t kUndoMessageMs = 3000;

struct SceneApplier {
  static void run(Scene& s, const protocol::Command& command) {
    const bool grouped = !std::holds_alternative<protocol::Undo>(command) &&
                         !std::holds_alternative<protocol::Redo>(command) &&
                         !std::holds_alternative<protocol::SetUndoLimits>(command);
    if (grouped) s.history_.before(s, command);
    std::visit([&](const auto& c) { handle(s, c); }, command);
    s.last_seq_ = protocol::sequence_number(command);
    if (grouped) s.history_.after(s, command);
  }

  template <class C>
  static void handle(Scene& s, const C& c) {
    using namespace protocol;
    ModellerState& m = s.state_;
    if constexpr (std::is_same_v<C, ServerShutdown>) {
      s.shut_down_ = true;
    } else if constexpr (std::is_same_v<C, ToggleDebugMesh>) {
      m.debug_mesh = !m.debug_mesh;
    } else if constexpr (std::is_same_v<C, Create>) {
      CreationRecord rec;
      rec.kind = c.kind;
      rec.shape = c.kind == ModellerKind::blob ? c.shape : BlobShape::none;
      rec.centre = c.centre;
      rec.size_m = c.size_m;
      rec.mesh_format = c.mesh_format;
      rec.mesh_bytes = c.mesh_bytes;
      rec.mesh_name = c.mesh_reference;
      rebuild(s, std::move(rec));
    } else if constexpr (std::is_same_v<C, LoadMesh>) {
      CreationRecord rec;
      rec.kind = ModellerKind::blob;
      rec.shape = BlobShape::imported;
      rec.mesh_format = c.format;
      rec.mesh_bytes = c.bytes;
      rec.mesh_name = c.name;
      rebuild(s, std::move(rec));
    } else if constexpr (std::is_same_v<C, Reset>) {
      CreationRecord rec = s.creation_;
      rebuild(s, std::move(rec));
    } else if constexpr (std::is_same_v<C, Action>) {
      apply_action(s.mesh_, m, s.creation_.kind, c);
    } else if constexpr (std::is_same_v<C, SetEditMode>) {
      m.edit_mode = c.mode;
    } else if constexpr (std::is_same_v<C, SetSelectedPiece>) {
      m.selected_piece = c.piece_id;
    } else if constexpr (std::is_same_v<C, SetDragging>) {
      m.drag.dragging = c.dragging;
      if (!c.dragging) finish_drag(s.mesh_, m);
    } else if constexpr (std::is_same_v<C, SetDraggingParams>) {
      m.drag.direction = c.direction;
      m.drag.constrained = c.constrained;
      m.drag.falloff_m = c.falloff_m;
    } else if constexpr (std::is_same_v<C, SetInUse>) {
      m.in_use = c.in_use;
    } else if constexpr (std::is_same_v<C, SetColor>) {
      m.color = c.color;
    } else if constexpr (std::is_same_v<C, SetQuality>) {
      // Bounded, so no command can make a clean-up or a primitive explode in size.
      if (std::isfinite(c.edge_length_m)) {
        m.quality_edge_length_m = std::clamp(c.edge_length_m, kMinEdgeLengthM, kMaxEdgeLengthM);
        set_quality(s.mesh_, m.quality_edge_length_m);
      }
    } else if constexpr (std::is_same_v<C, SetCursorRadius>) {
      m.cursor_radius_m = c.radius_m;
    } else if constexpr (std::is_same_v<C, Undo> || std::is_same_v<C, Redo>) {
      const std::string text = std::is_same_v<C, Undo> ? s.history_.undo(s) : s.history_.redo(s);
      if (!m.info.fixed) show_message(m.info, text, Rgba{1, 1, 1, 1}, kUndoMessageMs, c.seq);
    } else if constexpr (std::is_same_v<C, SetUndoLimits>) {
      s.history_.set_limits(clamp_limits(c.max_edits, c.max_bytes));
    } else if constexpr (std::is_same_v<C, ObjectCommand>) {
      ObjectsChange prior = SceneObjects::apply(s, c);
      s.history_.keep_objects(s, std::move(prior));
    } else if constexpr (std::is_same_v<C, PipeEdit>) {
      // Refused edits change nothing but the info screen (the same text everywhere).
      const base::Status done = apply_pipe_edit(s.mesh_, m, s.creation_.kind, c);
      if (!done && !m.info.fixed)
        show_message(m.info, done.error().message(), Rgba{1, 0.3f, 0.3f, 1}, 5000, c.seq);
    } else if constexpr (std::is_same_v<C, MeshSaved>) {
      m.gallery.insert(m.gallery.begin(), GalleryEntry{c.name, c.seq});
      if (m.gallery.size() > kGallerySaves) m.gallery.resize(kGallerySaves);
    } else if constexpr (std::is_same_v<C, ToolMode>) {
      m.tools.tool_set = c.tool_set;
    } else if constexpr (std::is_same_v<C, ToolSelect>) {
      m.tools.selected = c.tool_id;
    } else if constexpr (std::is_same_v<C, ToolHighlight>) {
      if (c.highlighted) {
        m.tools.highlighted = c.tool_id;
        m.tools.highlight_color = c.color;
      } else if (m.tools.highlighted == c.tool_id) {
        m.tools.highlighted = kNoTool;
        m.tools.highlight_color = Rgba{};
      }
    } else if constexpr (std::is_same_v<C, InfoMessage>) {
      if (!m.info.fixed) show_message(m.info, c.text, c.color, c.duration_ms, c.seq);
    } else if constexpr (std::is_same_v<C, InfoTexture>) {
      if (!m.info.fixed) {
        m.info.texture_id = c.image_id;
        m.info.texture_bytes = c.image_bytes;
      }
    } else if constexpr (std::is_same_v<C, InfoFixed>) {
      m.info.fixed = c.fixed;
    }
    // Session commands never get here: validate_command rejects them.
  }

  // CREATE, LOAD_MESH and RESET: a new modeller from `rec` (the scene is replaced,
  // thesis: switching tools erases it; scene mode makes a new object first). A load as
  // saved (MeshFormat ply_object / ply_room) becomes the modeller its file names. Colour, radius,
  // quality, tools and the info screen stay; a mesh that cannot be built leaves the mesh empty and
  // says why.
  static void rebuild(Scene& s, CreationRecord rec) {
    ModellerState& m = s.state_;
    end_drag(m);
    m.drag.dragging = false;
    m.pipes = PipeState{};
    m.selected_piece = 0;
    m.in_use = false;
    auto built = build_modeller(rec, m.quality_edge_length_m);
    const mesh::Mesh* kept = s.history_.keep_rebuilt(s);  // the edit keeps the old mesh
    if (built) {
      ModellerBuild& b = built.value();
      s.mesh_ = std::move(b.mesh);
      rec.kind = b.kind;  // an object loaded as saved is what its file says
      rec.shape = b.shape;
      m.pipes.set = std::move(b.pipes);
    } else {
      s.mesh_ = mesh::Mesh{};
      set_quality(s.mesh_, m.quality_edge_length_m);
      if (!m.info.fixed)
        show_message(m.info, built.error().message(), Rgba{1, 0.3f, 0.3f, 1}, 5000,
                     s.last_seq_ + 1);
    }
    if (kept) s.mesh_.continue_journal_from(*kept);
    m.drag.constrained = rec.kind == protocol::ModellerKind::landscape;
    m.drag.direction = {0, 1, 0};
    m.drag.falloff_m = 0;
    s.creation_ = std::move(rec);
    s.creation_hash_.reset();
  }

  static void show_message(InfoScreenState& info, const std::string& text, const Rgba& color,
                           std::uint32_t duration_ms, std::uint64_t seq) {
    info.text = text;
    info.color = color;
    info.duration_ms = duration_ms;
    info.message_seq = seq;
  }
};

ApplyResult Scene::apply(const protocol::Command& command) {
  if (auto rejection = validate_command(*this, command)) return ApplyResult(std::move(*rejection));
  hash_cache_.reset();
  SceneApplier::run(*this, command);
  hash_cache_.reset();
  return ApplyResult();
}

}  // namespace imc::replica
