// The undo history of a Scene (docs/architecture.md §5 "Undo and redo"): the edits it
// went through, each holding the other side of itself (the prior contents of every mesh
// slot it touched, or the whole prior mesh for a rebuild; the document fields; the
// creation record when it changed), so UNDO and REDO swap sides and restore the same
// bits. Edits are grouped from the command stream alone (opener_kind), identically on
// every instance. Replicated state: in the snapshot (docs/scene_format.md §7) and, as
// its digest, in the Scene hash. Owned by one Scene; single-threaded; changed only
// through Scene::apply.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "mesh/mesh.h"
#include "mesh/patch_codec.h"
#include "protocol/command.h"
#include "replica/scene_state.h"

namespace imc::replica {

class Scene;

// What an edit was, as the info screen names it ("Undo: drag").
enum class EditKind : std::uint8_t {
  edit = 0,  // a document change by a command that opens no edit (after an undo)
  drag = 1,
  sculpt = 2,
  paint = 3,
  pipe = 4,
  reset = 5,
  modeller = 6,
  load = 7,
  colour = 8,
  quality = 9,
  // Scene mode (OBJECT): a new object (with the CREATE or LOAD_MESH right after it),
  // another active object, a move (one grab, press to release), a copy, a deletion.
  new_object = 10,
  select_object = 11,
  move_object = 12,
  duplicate_object = 13,
  delete_object = 14,
  // PIPE_EDIT, one edit per command.
  delete_pipe = 15,
  cut_pipe = 16,
  shorten_pipe = 17,
  pipe_radius = 18,
};
inline constexpr EditKind kLastEditKind = EditKind::pipe_radius;
[[nodiscard]] std::string_view edit_name(EditKind kind);

// The bounds of the history (config [undo], SET_UNDO_LIMITS). Sizes are the bytes the
// edits take in the snapshot (docs/scene_format.md §7), the same on every instance.
struct UndoLimits {
  std::uint32_t max_edits = 256;
  std::uint64_t max_bytes = std::uint64_t{64} << 20;
  bool operator==(const UndoLimits&) const = default;
};
inline constexpr UndoLimits kDefaultUndoLimits{};
inline constexpr std::uint32_t kMaxUndoEdits = 1u << 20;
inline constexpr std::uint64_t kMinUndoBytes = std::uint64_t{1} << 20;
inline constexpr std::uint64_t kMaxUndoBytes = std::uint64_t{1} << 40;
// SET_UNDO_LIMITS clamps to these ranges: 1..kMaxUndoEdits edits, 1 MiB..1 TiB.
[[nodiscard]] UndoLimits clamp_limits(std::uint32_t max_edits, std::uint64_t max_bytes);

// One edit: the commands first_seq..last_seq and the other side of them.
struct Edit {
  EditKind kind = EditKind::edit;
  std::uint64_t first_seq = 0;
  std::uint64_t last_seq = 0;
  DocumentState doc;                       // the document fields on the other side
  std::optional<CreationRecord> creation;  // the other side's creation (rebuilds only)
  std::optional<mesh::Mesh> mesh;          // rebuilds: the whole mesh of the other side
  mesh::Mesh::Patch patch;                 // otherwise: the other side of the touched slots
  // Scene mode: the other side of the object table (OBJECT edits). Undo swaps the mesh
  // part (a new object's CREATE) first and then the objects, redo the other way round;
  // an object edit without a mesh part swaps no document fields (they travel with the
  // objects).
  std::optional<ObjectsChange> objects;
  // Caches, not state: the entry's size in the snapshot and its digest.
  mutable std::uint64_t size = 0;
  mutable std::optional<std::uint64_t> digest;
};

// Which edit a command opens, if any: ACTION begin (drag, sculpt, paint or pipe by what
// it does in `scene`), CREATE, LOAD_MESH, RESET, SET_COLOR, SET_QUALITY.
[[nodiscard]] std::optional<EditKind> opener_kind(const Scene& scene,
                                                  const protocol::Command& command);

class UndoHistory {
 public:
  // Scene::apply around each command (not UNDO, REDO, SET_UNDO_LIMITS): before()
  // closes the open edit at an opener and starts recording; after() keeps what changed.
  void before(Scene& scene, const protocol::Command& command);
  void after(Scene& scene, const protocol::Command& command);
  // CREATE, LOAD_MESH and RESET, just before they replace the mesh and creation record:
  // the edit keeps the old ones whole (moved, not copied). Returns the kept mesh (its
  // journal is what the new mesh continues), or nullptr when nothing was kept.
  const mesh::Mesh* keep_rebuilt(Scene& scene);
  // OBJECT, after it swapped the object table: the edit keeps the side it came from
  // (nothing when the command joined the open edit: a grab's later moves).
  void keep_objects(Scene& scene, ObjectsChange prior);
  // UNDO / REDO: the info screen text ("Undo: drag", "Nothing to undo").
  std::string undo(Scene& scene);
  std::string redo(Scene& scene);
  void set_limits(const UndoLimits& limits);

  [[nodiscard]] const UndoLimits& limits() const { return limits_; }
  // Oldest first. While an edit is open (is_open()), undo_edits().back() is it, and
  // its patch is still being recorded in the Scene's mesh.
  [[nodiscard]] std::span<const Edit> undo_edits() const { return undo_; }
  // The next to redo is back().
  [[nodiscard]] std::span<const Edit> redo_edits() const { return redo_; }
  [[nodiscard]] bool is_open() const { return open_; }
  // Snapshot bytes of all edits (what the budget counts).
  [[nodiscard]] std::uint64_t bytes() const;
  // No edit and default limits: the Scene hash and bytes are then those of format 1.
  [[nodiscard]] bool is_empty() const {
    return undo_.empty() && redo_.empty() && !open_ && limits_ == kDefaultUndoLimits;
  }

  // XXH3-64 digest (docs/scene_format.md §7.4). `cached` reuses the entries' digests and
  // the open patch's chunk hashes; false recomputes everything from the contents.
  [[nodiscard]] std::uint64_t digest(const Scene& scene, bool cached) const;

  // The history section of canonical Scene bytes (docs/scene_format.md §7.1).
  void encode(const Scene& scene, std::vector<std::uint8_t>& out) const;
  // Raw offsets (from the section start) where each edit begins, for snapshot cuts.
  static std::vector<std::size_t> entry_offsets(std::span<const std::uint8_t> section);
  // Decodes a history section for `scene` (whose mesh, creation and modeller state are
  // already decoded): every edit's ids checked against its side's slot counts; an open
  // edit resumes recording in the scene's mesh. Errors name the offset.
  static base::Status decode(std::span<const std::uint8_t> section, std::uint64_t base_offset,
                             Scene& scene);

  // Test-only (replica/corruption.cpp): one bit of the newest sealed edit's content;
  // false when there is none. Drops the caches that would hide it.
  bool corrupt_for_test(std::uint64_t salt);

 private:
  void seal(Scene& scene);
  void commit(Scene& scene, const protocol::Command& command);
  void swap_sides(Scene& scene, Edit& edit, bool undoing);
  static void swap_mesh_part(Scene& scene, Edit& edit);
  void enforce_bytes();
  void refresh(Edit& edit) const;

  UndoLimits limits_;
  std::vector<Edit> undo_;  // oldest first
  std::vector<Edit> redo_;  // next to redo last
  bool open_ = false;       // undo_.back() is still recording
  // The edit the current command may open (during a command only).
  std::optional<Edit> pending_;
  // Caches, not state.
  std::uint64_t total_bytes_ = 0;  // of the sealed edits
  mutable mesh::PatchDigestCache open_cache_;
  mutable std::optional<std::uint64_t> open_doc_digest_;
  mutable std::optional<std::uint64_t> sealed_digest_;
};

}  // namespace imc::replica
