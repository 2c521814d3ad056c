// The mesh state hash: XXH3-64 over a manifest of the canonical bytes
// (docs/mesh_format.md §4): the 56-byte header followed by the XXH3-64 of every
// 64-element chunk of each record array and free list. state_hash(mesh) reuses the
// chunk hashes cached in the mesh and rehashes only chunks touched since, so an edit
// costs O(touched chunks + chunk count / 8 bytes); hash_of_bytes() recomputes the
// same value from serialized bytes alone. Replicated path; single-threaded.
#pragma once

#include <cstdint>
#include <span>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

// Incremental: updates the mesh's (mutable, not-state) chunk cache.
[[nodiscard]] std::uint64_t state_hash(const Mesh& mesh);
// From scratch, ignoring and not touching the cache (same value as state_hash).
[[nodiscard]] std::uint64_t full_state_hash(const Mesh& mesh);
// From canonical bytes (as written by serialize); fails on bytes whose header and
// length disagree, naming the offset.
[[nodiscard]] base::Result<std::uint64_t> hash_of_bytes(std::span<const std::uint8_t> bytes);
// Fills the mesh's chunk cache from `bytes`, which must be serialize(mesh) exactly
// (deserialize calls it with the bytes it decoded), so the next state_hash() hashes
// only the manifest. Same values as refreshing from the records.
void seed_state_hash(const Mesh& mesh, std::span<const std::uint8_t> bytes);

}  // namespace imc::mesh
