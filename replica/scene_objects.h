// Scene mode (docs/architecture.md §5 "Scene objects", docs/scene_format.md §8): the
// OBJECT command, the swap of object tables that both it and undo/redo go through, and
// the objects section's bytes and digest. Internal to replica/; replicated path (only
// ordered containers, fixed-width fields, no libm).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"
#include "protocol/command.h"
#include "replica/scene_state.h"

namespace imc::replica {

class Scene;

struct SceneObjects {
  // A transform OBJECT may carry and a snapshot may hold: finite, a unit quaternion
  // (|q|^2 within 1e-3 of 1) and a scale in [kMinObjectScale, kMaxObjectScale]. Empty
  // when valid, else what is wrong.
  [[nodiscard]] static std::string check_transform(const Transform& t);
  // What is wrong with OBJECT `c` on `scene` beyond seq and hash (the object it names,
  // the vertex check data), as (field, expected, found); empty when nothing.
  [[nodiscard]] static std::vector<protocol::Difference> check(const Scene& scene,
                                                               const protocol::ObjectCommand& c);
  // Applies a checked OBJECT: builds the side the Scene goes to, swaps, and returns the
  // side it came from (what undo keeps).
  static ObjectsChange apply(Scene& scene, const protocol::ObjectCommand& c);
  // Turns the Scene into `change`'s side and leaves the Scene's former side in it, so
  // swapping again goes back, bit for bit. All objects are parked for the swap and the
  // (possibly new) active one is taken out again.
  static void swap(Scene& scene, ObjectsChange& change);
  // The mesh, creation record and document fields of `id` (active or parked), or null.
  [[nodiscard]] static const mesh::Mesh* mesh_of(const Scene& scene, std::uint32_t id);

  // XXH3-64 of the object table (§8.2); cached in the Scene until the table changes.
  [[nodiscard]] static std::uint64_t digest(const Scene& scene, bool cached);
  // The objects section (§8.1) and its decoder (after the active object is decoded).
  static void encode(const Scene& scene, std::vector<std::uint8_t>& out);
  [[nodiscard]] static base::Status decode(std::span<const std::uint8_t> section,
                                           std::uint64_t base_offset, Scene& scene);
  // Offsets (from the section start) where each parked object begins, for snapshot cuts.
  [[nodiscard]] static std::vector<std::size_t> entry_offsets(std::span<const std::uint8_t> b);

  // One object as the objects section and undo entries hold it: u64 length, then id,
  // transform, creation, document and the mesh's canonical bytes.
  static void encode_object(const SceneObject& o, std::vector<std::uint8_t>& out);
  [[nodiscard]] static base::Result<SceneObject> decode_object(std::span<const std::uint8_t> b,
                                                               std::uint64_t at, std::size_t& used);
  [[nodiscard]] static std::uint64_t object_digest(const SceneObject& o, bool cached);
  [[nodiscard]] static std::uint64_t object_size(const SceneObject& o);
};

inline constexpr float kMinObjectScale = 1.0f / 64.0f;
inline constexpr float kMaxObjectScale = 64.0f;

}  // namespace imc::replica
