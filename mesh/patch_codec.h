// Canonical bytes and digest of a Mesh::Patch, one side of an edit kept in a Scene's undo
// history (docs/scene_format.md §7.3). The one header the history's encoder, decoder and
// hash include. Little-endian; records as in docs/mesh_format.md. Pure functions, no
// threads; replicated path (the digest is part of the Scene hash).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mesh/mesh.h"

namespace imc::mesh {

// Chunk hashes of the lists of a patch that only grows at the end (an edit being
// recorded), so its digest costs O(new items + one partial chunk) per call. Not state:
// clear() it whenever the patch is replaced or shrinks.
struct PatchDigestCache {
  std::vector<std::uint64_t> chunks[6];  // vertex, half-edge, face records; their free tails
  void clear() {
    for (auto& c : chunks) c.clear();
  }
};

[[nodiscard]] std::size_t patch_size(const Mesh::Patch& patch);
// Appends the patch's bytes to `out`.
void encode_patch(const Mesh::Patch& patch, std::vector<std::uint8_t>& out);
// The patch `bytes` hold, exactly all of them. Every id is checked against the slot
// counts of the patch's own side, flags and parameters as in mesh bytes; errors name
// the offset (base_offset + position): "undo patch at offset 90: vertex 3 halfedge: id 70
// out of range (64 slots)".
[[nodiscard]] base::Result<Mesh::Patch> decode_patch(std::span<const std::uint8_t> bytes,
                                                     std::uint64_t base_offset = 0);
// XXH3-64 of the patch's manifest (docs/scene_format.md §7.4). With a cache, the chunk
// hashes of full chunks are kept in it and reused.
[[nodiscard]] std::uint64_t patch_digest(const Mesh::Patch& patch,
                                         PatchDigestCache* cache = nullptr);

}  // namespace imc::mesh
