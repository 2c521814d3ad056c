// Typed element indices of the half-edge mesh (VertexId, HalfEdgeId, FaceId). The mesh
// API returns base::Result (base/error.h) instead of throwing; this header brings it in.
// Plain values, no ownership, no threads. On the replicated path: ids are array
// indices, identical on every instance, and their order is the total order that all
// deterministic work queues sort by.
#pragma once

#include <compare>
#include <cstdint>

#include "base/error.h"

namespace imc::mesh {

// One index type per element kind, so a vertex index can never be passed as a face.
// The default-constructed id is invalid (0xFFFFFFFF), which is also its wire value.
template <class Tag>
struct Id {
  static constexpr std::uint32_t kInvalid = 0xFFFFFFFFu;

  std::uint32_t idx = kInvalid;

  constexpr Id() = default;
  constexpr explicit Id(std::uint32_t i) : idx(i) {}

  [[nodiscard]] constexpr bool is_valid() const { return idx != kInvalid; }
  [[nodiscard]] constexpr std::uint32_t value() const { return idx; }
  constexpr auto operator<=>(const Id&) const = default;
};

struct VertexTag {};
struct HalfEdgeTag {};
struct FaceTag {};
using VertexId = Id<VertexTag>;
using HalfEdgeId = Id<HalfEdgeTag>;
using FaceId = Id<FaceTag>;

}  // namespace imc::mesh
