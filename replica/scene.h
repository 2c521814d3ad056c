// Scene: the replicated state of one instance (the mesh, the modeller state and the undo
// history) and Scene::apply, the only function that changes it (DESIGN.md §1). apply is
// pure and deterministic: validation, then the whole command including its tessellation
// clean-up. A Scene is a plain value owned by one thread (master core, replica core,
// harness); no I/O, no clocks. Canonical bytes and hash: docs/scene_format.md.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "mesh/mesh.h"
#include "protocol/command.h"
#include "protocol/snapshot_columns.h"
#include "replica/scene_state.h"
#include "replica/undo_history.h"
#include "replica/validation.h"

namespace imc::replica {

inline constexpr std::uint8_t kSceneMagic[4] = {'I', 'M', 'S', 'C'};
// Version 1: no undo history (what a Scene with an empty history writes, bit for bit);
// version 2: a 36-byte header (the history section's length after version 1's fields)
// and the history section after the mesh (docs/scene_format.md §1, §7); version 3
// (scene mode): a 44-byte header (the objects section's length after the history's)
// and the objects section last (§8). Each is written only when it has what the one
// before lacks, so a Scene keeps the bytes and hash of the oldest version that holds it.
inline constexpr std::uint32_t kSceneFormatVersion = 3;
inline constexpr std::uint32_t kSceneFormatHistory = 2;
inline constexpr std::size_t kSceneHeaderBytes = 28;
inline constexpr std::size_t kSceneHeaderBytesV2 = 36;
inline constexpr std::size_t kSceneHeaderBytesV3 = 44;

// What apply did: nothing (rejected, with the report), or the command whole.
class ApplyResult {
 public:
  ApplyResult() = default;
  explicit ApplyResult(Rejection r) : rejection_(std::move(r)) {}
  [[nodiscard]] bool ok() const { return !rejection_.has_value(); }
  explicit operator bool() const { return ok(); }
  [[nodiscard]] const Rejection& rejection() const { return *rejection_; }

 private:
  std::optional<Rejection> rejection_;
};

class Scene {
 public:
  // The state every instance starts from: an empty mesh, default modeller state,
  // seq 0. The master's first commands (quality, landscape) build the start scene.
  Scene() = default;

  // Validates (validate_command) and, when valid, applies the command whole.
  // Session commands are never applied (rejected with field "command").
  ApplyResult apply(const protocol::Command& command);

  [[nodiscard]] const mesh::Mesh& mesh() const { return mesh_; }
  [[nodiscard]] const ModellerState& state() const { return state_; }
  [[nodiscard]] const CreationRecord& creation() const { return creation_; }
  [[nodiscard]] std::uint64_t last_seq() const { return last_seq_; }
  [[nodiscard]] bool is_shut_down() const { return shut_down_; }
  [[nodiscard]] const UndoHistory& history() const { return history_; }
  // Scene mode: the active object's id and transform (mesh(), creation() and the
  // document fields of state() are its own) and the other objects.
  [[nodiscard]] const ObjectTable& objects() const { return objects_; }

  // The Scene hash, what every command's pre-state hash and the lockstep compare: the
  // content hash while the undo history is empty, else XXH3-64 of (content hash, history
  // digest) (docs/scene_format.md §4). Cheap per action (the mesh hash is incremental,
  // the creation record's hash and the sealed edits' digests are cached).
  [[nodiscard]] std::uint64_t hash() const;
  // The same value recomputed from scratch (no caches), for tests and checks.
  [[nodiscard]] std::uint64_t full_hash() const;
  // Everything but the undo history: the XXH3-64 of the manifest of format version 1
  // (docs/scene_format.md §4), the value `final` lines print and captures/*.hash hold.
  [[nodiscard]] std::uint64_t content_hash() const;
  // What UNDO and REDO restore: the creation record, the document fields of the
  // modeller state (DocumentState) and the mesh (docs/scene_format.md §4). After UNDO
  // it equals its value before the undone edit's first command; after REDO, after its
  // last.
  [[nodiscard]] std::uint64_t document_hash() const;

  [[nodiscard]] std::vector<std::uint8_t> to_bytes() const;
  // The same bytes into `out` (resized; its capacity is reused, as by the master's
  // snapshots).
  void to_bytes_into(std::vector<std::uint8_t>& out) const;
  // Where the sections of canonical bytes begin (modeller/creation end, mesh records,
  // half-edges, faces, free lists): the cuts of a snapshot (protocol::SnapshotEncoder),
  // so a section that grows does not shift the segments of the next. Best effort on
  // malformed bytes (fewer cuts); never reads out of range.
  [[nodiscard]] static std::vector<std::size_t> section_offsets(
      std::span<const std::uint8_t> canonical);
  // The same sections with the mesh records' layouts (vertex, half-edge and face
  // fields, the free lists' ids), so the snapshot splits them into columns before
  // deflate (protocol/snapshot_columns.h, docs/wire/snapshot.md version 3). What the
  // master's snapshots are encoded with.
  [[nodiscard]] static std::vector<protocol::SnapshotSection> snapshot_sections(
      std::span<const std::uint8_t> canonical);
  // Snapshot restore. Any malformed input gives an error naming the offset and field;
  // never a crash or a half-built Scene. The mesh's hash chunks are taken from the
  // bytes while decoding (mesh::deserialize), so hash() right after it verifies the
  // restored state against the bytes received at the cost of the manifest only.
  [[nodiscard]] static base::Result<Scene> from_bytes(std::span<const std::uint8_t> bytes);
  // The same, decoding the mesh into `spare`'s mesh memory (mesh::deserialize with a
  // spare); `spare` is consumed either way.
  [[nodiscard]] static base::Result<Scene> from_bytes(std::span<const std::uint8_t> bytes,
                                                      Scene&& spare);
  // Hash of canonical bytes without building a Scene (equals from_bytes(b).hash()).
  [[nodiscard]] static base::Result<std::uint64_t> hash_of_bytes(
      std::span<const std::uint8_t> bytes);

  // Test-only access for replica/corruption.cpp (deliberate divergences). Each call
  // drops the cached hash: mutate right away, before the next hash().
  mesh::Mesh& mutable_mesh_for_corruption() {
    hash_cache_.reset();
    return mesh_;
  }
  ModellerState& mutable_state_for_corruption() {
    hash_cache_.reset();
    return state_;
  }
  UndoHistory& mutable_history_for_corruption() {
    hash_cache_.reset();
    return history_;
  }

 private:
  friend struct SceneCodec;
  friend struct SceneApplier;
  friend struct SceneObjects;
  friend struct ObjectSwap;
  friend class UndoHistory;
  std::uint64_t creation_hash() const;

  mesh::Mesh mesh_;
  ModellerState state_;
  CreationRecord creation_;
  std::uint64_t last_seq_ = 0;
  bool shut_down_ = false;
  UndoHistory history_;
  ObjectTable objects_;
  mutable std::optional<std::uint64_t> creation_hash_;   // cache, not state
  mutable std::optional<std::uint64_t> objects_digest_;  // cache, not state
  // hash() of the state at mesh revision hash_revision_ (cache, not state): apply
  // and the corruption accessors drop it, a mesh mutation changes the revision.
  mutable std::optional<std::uint64_t> hash_cache_;
  mutable std::uint64_t hash_revision_ = 0;
};

}  // namespace imc::replica
