// Edit grouping, UNDO and REDO (see undo_history.h, docs/architecture.md §5).
#include "replica/undo_history.h"

#include <algorithm>
#include <bit>
#include <utility>

#include "protocol/bytes.h"
#include "replica/scene.h"
#include "replica/scene_fields.h"
#include "replica/scene_objects.h"

namespace imc::replica {
namespace {

using protocol::Action;
using protocol::Command;
using protocol::DragPhase;

// What an ACTION does in `scene` (before it is applied), as apply_action decides it.
EditKind action_kind(const Scene& scene, const Action& a) {
  if (a.sculpt != protocol::SculptDirection::none) return EditKind::sculpt;
  const ModellerState& m = scene.state();
  if (m.edit_mode == protocol::EditMode::paint && a.phase != DragPhase::end &&
      (a.phase == DragPhase::none || (!m.drag.has_selection && !m.pipes.drawing))) {
    return EditKind::paint;
  }
  return scene.creation().kind == protocol::ModellerKind::pipes ? EditKind::pipe : EditKind::drag;
}

// The kind of an edit that a command opening no edit starts (after an undo).
EditKind implicit_kind(const Scene& scene, const Command& c) {
  if (const auto* a = std::get_if<Action>(&c)) return action_kind(scene, *a);
  if (std::holds_alternative<protocol::SetDragging>(c)) return EditKind::drag;
  return EditKind::edit;
}

// Commands that change only the session's part of the Scene (never the mesh, the
// creation record or a document field): they open no edit and need no recording.
bool session_only(const Command& c) {
  return std::holds_alternative<protocol::ServerShutdown>(c) ||
         std::holds_alternative<protocol::ToggleDebugMesh>(c) ||
         std::holds_alternative<protocol::SetEditMode>(c) ||
         std::holds_alternative<protocol::SetInUse>(c) ||
         std::holds_alternative<protocol::SetCursorRadius>(c) ||
         std::holds_alternative<protocol::MeshSaved>(c) ||
         std::holds_alternative<protocol::ToolMode>(c) ||
         std::holds_alternative<protocol::ToolSelect>(c) ||
         std::holds_alternative<protocol::ToolHighlight>(c) ||
         std::holds_alternative<protocol::InfoMessage>(c) ||
         std::holds_alternative<protocol::InfoTexture>(c) ||
         std::holds_alternative<protocol::InfoFixed>(c);
}

EditKind object_kind(protocol::ObjectOp op) {
  switch (op) {
    case protocol::ObjectOp::add:
      return EditKind::new_object;
    case protocol::ObjectOp::select:
      return EditKind::select_object;
    case protocol::ObjectOp::transform:
    case protocol::ObjectOp::grab:
      return EditKind::move_object;
    case protocol::ObjectOp::duplicate:
      return EditKind::duplicate_object;
    case protocol::ObjectOp::remove:
      return EditKind::delete_object;
  }
  return EditKind::edit;
}

EditKind pipe_edit_kind(protocol::PipeEditOp op) {
  switch (op) {
    case protocol::PipeEditOp::remove:
      return EditKind::delete_pipe;
    case protocol::PipeEditOp::cut:
      return EditKind::cut_pipe;
    case protocol::PipeEditOp::shorten:
      return EditKind::shorten_pipe;
    case protocol::PipeEditOp::radius:
      return EditKind::pipe_radius;
  }
  return EditKind::edit;
}

// The open edit a command joins instead of opening its own: a grab's later moves of the
// same object, and the CREATE or LOAD_MESH right after a new object (one edit: undo
// removes the object it built).
bool joins_open_edit(const Scene& scene, const Command& c) {
  const UndoHistory& h = scene.history();
  if (!h.is_open()) return false;
  const Edit& e = h.undo_edits().back();
  if (const auto* o = std::get_if<protocol::ObjectCommand>(&c)) {
    return o->op == protocol::ObjectOp::transform && e.kind == EditKind::move_object && e.objects &&
           e.objects->transforms.size() == 1 && e.objects->transforms[0].first == o->object_id;
  }
  const bool builds =
      std::holds_alternative<protocol::Create>(c) || std::holds_alternative<protocol::LoadMesh>(c);
  return builds && e.kind == EditKind::new_object && !e.mesh &&
         e.last_seq + 1 == protocol::sequence_number(c);
}

bool is_rebuild(const Command& c) {
  return std::holds_alternative<protocol::Create>(c) ||
         std::holds_alternative<protocol::LoadMesh>(c) ||
         std::holds_alternative<protocol::Reset>(c);
}

// Bitwise: a -0.0 that became +0.0 is a change (operator== would miss it).
bool same_document(const DocumentState& a, const DocumentState& b) {
  protocol::Bytes x, y;
  protocol::Writer wx(x), wy(y);
  fields::document_fields(wx, const_cast<DocumentState&>(a));  // the writer never modifies
  fields::document_fields(wy, const_cast<DocumentState&>(b));
  return x == y;
}

}  // namespace

std::string_view edit_name(EditKind kind) {
  switch (kind) {
    case EditKind::edit:
      return "edit";
    case EditKind::drag:
      return "drag";
    case EditKind::sculpt:
      return "sculpt";
    case EditKind::paint:
      return "paint";
    case EditKind::pipe:
      return "pipe";
    case EditKind::reset:
      return "reset";
    case EditKind::modeller:
      return "modeller";
    case EditKind::load:
      return "load";
    case EditKind::colour:
      return "colour";
    case EditKind::quality:
      return "quality";
    case EditKind::new_object:
      return "new object";
    case EditKind::select_object:
      return "select object";
    case EditKind::move_object:
      return "move object";
    case EditKind::duplicate_object:
      return "duplicate";
    case EditKind::delete_object:
      return "delete object";
    case EditKind::delete_pipe:
      return "delete pipe";
    case EditKind::cut_pipe:
      return "cut pipe";
    case EditKind::shorten_pipe:
      return "shorten pipe";
    case EditKind::pipe_radius:
      return "pipe radius";
  }
  return "edit";
}

UndoLimits clamp_limits(std::uint32_t max_edits, std::uint64_t max_bytes) {
  return UndoLimits{std::clamp<std::uint32_t>(max_edits, 1, kMaxUndoEdits),
                    std::clamp<std::uint64_t>(max_bytes, kMinUndoBytes, kMaxUndoBytes)};
}

std::optional<EditKind> opener_kind(const Scene& scene, const Command& c) {
  if (joins_open_edit(scene, c)) return std::nullopt;
  if (const auto* o = std::get_if<protocol::ObjectCommand>(&c)) return object_kind(o->op);
  if (const auto* e = std::get_if<protocol::PipeEdit>(&c)) return pipe_edit_kind(e->op);
  if (const auto* a = std::get_if<Action>(&c)) {
    if (a->phase == DragPhase::begin) return action_kind(scene, *a);
    return std::nullopt;
  }
  if (std::holds_alternative<protocol::Create>(c)) return EditKind::modeller;
  if (std::holds_alternative<protocol::LoadMesh>(c)) return EditKind::load;
  if (std::holds_alternative<protocol::Reset>(c)) return EditKind::reset;
  if (std::holds_alternative<protocol::SetColor>(c)) return EditKind::colour;
  if (std::holds_alternative<protocol::SetQuality>(c)) return EditKind::quality;
  return std::nullopt;
}

void UndoHistory::before(Scene& scene, const Command& command) {
  const std::optional<EditKind> opener = opener_kind(scene, command);
  if (opener) seal(scene);
  if (open_ || session_only(command)) return;  // joins the open edit / changes no document
  Edit e;
  e.kind = opener ? *opener : implicit_kind(scene, command);
  e.first_seq = protocol::sequence_number(command);
  e.doc = document_of(scene.state_);
  pending_ = std::move(e);
  if (!is_rebuild(command) && !std::holds_alternative<protocol::ObjectCommand>(command))
    scene.mesh_.begin_recording();
}

const mesh::Mesh* UndoHistory::keep_rebuilt(Scene& scene) {
  Edit* e = pending_ ? &*pending_ : nullptr;
  if (!e && open_ && undo_.back().kind == EditKind::new_object) e = &undo_.back();  // joined
  if (!e || e->mesh) return nullptr;
  if (scene.mesh_.is_recording()) (void)scene.mesh_.end_recording();
  e->mesh = std::move(scene.mesh_);
  e->mesh->drop_derived();
  e->creation = std::move(scene.creation_);  // RESET copied what it rebuilds
  scene.mesh_ = mesh::Mesh{};
  scene.creation_ = CreationRecord{};
  return &*e->mesh;
}

void UndoHistory::keep_objects(Scene& scene, ObjectsChange prior) {
  if (!pending_) return;  // a later move of an open grab: the edit has its first side
  pending_->objects = std::move(prior);
  // The document fields travel with the objects; a new object's edit keeps its own
  // (empty) ones, which the CREATE joining it swaps with what it builds.
  pending_->doc =
      pending_->kind == EditKind::new_object ? document_of(scene.state_) : DocumentState{};
}

void UndoHistory::after(Scene& scene, const Command& command) {
  if (open_) {
    undo_.back().last_seq = protocol::sequence_number(command);
    return;
  }
  if (!pending_) return;
  const bool changed = pending_->mesh || pending_->creation || pending_->objects ||
                       scene.mesh_.recording_changed() ||
                       !same_document(pending_->doc, document_of(scene.state_));
  if (!changed) {  // nothing to undo: the command opened no edit after all
    if (scene.mesh_.is_recording()) (void)scene.mesh_.end_recording();
    pending_.reset();
    return;
  }
  commit(scene, command);
}

void UndoHistory::commit(Scene& /*scene*/, const Command& command) {
  redo_.clear();  // a new edit after undos: the redo branch is gone
  Edit e = std::move(*pending_);
  pending_.reset();
  e.last_seq = protocol::sequence_number(command);
  undo_.push_back(std::move(e));
  open_ = true;
  open_cache_.clear();
  open_doc_digest_.reset();
  sealed_digest_.reset();
  while (undo_.size() > limits_.max_edits) undo_.erase(undo_.begin());  // oldest first
}

void UndoHistory::seal(Scene& scene) {
  if (!open_) return;
  Edit& e = undo_.back();
  if (!e.mesh && scene.mesh_.is_recording()) e.patch = scene.mesh_.end_recording();
  open_ = false;
  open_cache_.clear();
  open_doc_digest_.reset();
  sealed_digest_.reset();
  refresh(e);
  enforce_bytes();
}

std::uint64_t UndoHistory::bytes() const {
  std::uint64_t total = 0;
  const std::size_t sealed = undo_.size() - (open_ ? 1 : 0);
  for (std::size_t i = 0; i < sealed; ++i) total += undo_[i].size;
  for (const Edit& e : redo_) total += e.size;
  return total;
}

void UndoHistory::enforce_bytes() {
  const std::size_t keep_open = open_ ? 1 : 0;
  while (bytes() > limits_.max_bytes && undo_.size() > keep_open) {
    undo_.erase(undo_.begin());
    sealed_digest_.reset();
  }
  while (bytes() > limits_.max_bytes && !redo_.empty()) {  // only after SET_UNDO_LIMITS
    redo_.erase(redo_.begin());
    sealed_digest_.reset();
  }
}

void UndoHistory::set_limits(const UndoLimits& limits) {
  limits_ = limits;
  sealed_digest_.reset();
  const std::size_t keep_open = open_ ? 1 : 0;
  while (undo_.size() + redo_.size() > limits_.max_edits) {
    if (undo_.size() > keep_open) {
      undo_.erase(undo_.begin());
    } else {
      redo_.erase(redo_.begin());
    }
  }
  enforce_bytes();
}

void UndoHistory::swap_sides(Scene& scene, Edit& e, bool undoing) {
  if (e.objects && undoing) {
    if (e.mesh) swap_mesh_part(scene, e);
    SceneObjects::swap(scene, *e.objects);
  } else if (e.objects) {
    SceneObjects::swap(scene, *e.objects);
    if (e.mesh) swap_mesh_part(scene, e);
  } else {
    swap_mesh_part(scene, e);
  }
  e.digest.reset();
}

void UndoHistory::swap_mesh_part(Scene& scene, Edit& e) {
  if (e.mesh) {
    std::swap(scene.mesh_, *e.mesh);
    scene.mesh_.restore_derived();
    scene.mesh_.continue_journal_from(*e.mesh);
    e.mesh->drop_derived();
  } else {
    scene.mesh_.apply_patch(e.patch);
  }
  if (e.creation) {
    std::swap(scene.creation_, *e.creation);
    scene.creation_hash_.reset();
  }
  swap_document(scene.state_, e.doc);
}

std::string UndoHistory::undo(Scene& scene) {
  seal(scene);
  if (undo_.empty()) return "Nothing to undo";
  Edit e = std::move(undo_.back());
  undo_.pop_back();
  swap_sides(scene, e, true);
  refresh(e);
  std::string text = "Undo: " + std::string(edit_name(e.kind));
  redo_.push_back(std::move(e));
  sealed_digest_.reset();
  return text;
}

std::string UndoHistory::redo(Scene& scene) {
  seal(scene);
  if (redo_.empty()) return "Nothing to redo";
  Edit e = std::move(redo_.back());
  redo_.pop_back();
  swap_sides(scene, e, false);
  refresh(e);
  std::string text = "Redo: " + std::string(edit_name(e.kind));
  undo_.push_back(std::move(e));
  sealed_digest_.reset();
  return text;
}

bool UndoHistory::corrupt_for_test(std::uint64_t salt) {
  Edit* e = nullptr;
  if (undo_.size() > (open_ ? 1u : 0u)) {
    e = &undo_[undo_.size() - (open_ ? 2 : 1)];
  } else if (!redo_.empty()) {
    e = &redo_.back();
  }
  if (e == nullptr) return false;
  if (e->mesh && e->mesh->vertex_slots() > 0) {
    const mesh::VertexId v(static_cast<std::uint32_t>(salt % e->mesh->vertex_slots()));
    glm::vec3 p = e->mesh->position(v);
    p.x = std::bit_cast<float>(std::bit_cast<std::uint32_t>(p.x) ^ 1u);
    e->mesh->set_position(v, p);
  } else if (!e->patch.vertices.records.empty()) {
    auto& recs = e->patch.vertices.records;
    glm::vec3& p = recs[salt % recs.size()].position;
    p.y = std::bit_cast<float>(std::bit_cast<std::uint32_t>(p.y) ^ 1u);
  } else {
    e->doc.color[salt % 4] =
        std::bit_cast<float>(std::bit_cast<std::uint32_t>(e->doc.color[salt % 4]) ^ 1u);
  }
  e->digest.reset();
  sealed_digest_.reset();
  return true;
}

}  // namespace imc::replica
