// Test-only deliberate divergences: corrupts a Scene in one named way, deterministically
// (same Scene + kind + salt -> same corruption), so the detection and resync path can be
// exercised from outside (imc-replica --corrupt-at SEQ:WHAT, replay fuzzing). Never
// called on a normal run. Single-threaded; writes replicated state on purpose.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "base/error.h"
#include "replica/scene.h"

namespace imc::replica {

enum class CorruptionKind : std::uint8_t {
  vertex,      // one bit of a vertex position near the last edited region
  colour,      // one vertex colour channel
  freelist,    // one free-list entry (a free slot is added when the list is empty)
  radius,      // the cursor radius
  far_vertex,  // a position bit of the vertex farthest from the last edit: only the hash sees it
  edit_mode,   // modeller state: the edit mode
  drag,        // modeller state: the dragging flag
  info,        // modeller state: the info screen text
  gallery,     // modeller state: one gallery entry's name (errors when nothing was saved)
};

[[nodiscard]] std::string_view corruption_name(CorruptionKind kind);
// "vertex", "colour" (or "color"), "freelist", "radius", "far-vertex", "edit-mode",
// "drag", "info", "gallery".
[[nodiscard]] std::optional<CorruptionKind> parse_corruption(std::string_view name);

// `imc-replica --corrupt-at SEQ:WHAT`: corrupt right after applying SEQ.
struct CorruptAt {
  std::uint64_t seq = 0;
  CorruptionKind kind = CorruptionKind::vertex;
  bool operator==(const CorruptAt&) const = default;
};
// "1832:far-vertex" -> {1832, far_vertex}; errors name the part at fault and where it
// starts, e.g.
// "corrupt-at at offset 5: kind: expected
// vertex|colour|freelist|radius|far-vertex|edit-mode|drag|info|gallery, got bits".
[[nodiscard]] base::Result<CorruptAt> parse_corrupt_at(std::string_view text);

// Changes the Scene (and so its hash). `salt` picks among candidates. Errors when the
// Scene has nothing of that kind to corrupt (e.g. vertex on an empty mesh).
base::Status corrupt(Scene& scene, CorruptionKind kind, std::uint64_t salt = 0);

}  // namespace imc::replica
