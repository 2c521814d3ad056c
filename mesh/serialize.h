// Canonical little-endian serialisation of the whole mesh state (docs/mesh_format.md):
// the snapshot bytes and the input of the state hash. The one header both the encoder
// and the decoder (and mesh/state_hash) include. Pure functions, no threads.
// Replicated path: equal states give equal bytes; deserialize(serialize(m)) is m.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

inline constexpr std::uint32_t kMeshFormatVersion = 1;
inline constexpr std::uint8_t kMeshMagic[4] = {'I', 'M', 'C', 'M'};
inline constexpr std::size_t kHeaderBytes = 56;  // magic, version, params, counts
inline constexpr std::size_t kVertexBytes =
    41;  // pos 3xf32, rgba 4xf32, uv 2xf32, out u32, flags u8
inline constexpr std::size_t kHalfEdgeBytes = 21;  // origin, next, prev, mate, face u32, flags u8
inline constexpr std::size_t kFaceBytes = 5;       // halfedge u32, flags u8
inline constexpr std::size_t kIdBytes = 4;         // one free-list entry
// Flag bits.
inline constexpr std::uint8_t kFlagDeleted = 1;
inline constexpr std::uint8_t kFlagSharp = 2;  // half-edges only

[[nodiscard]] std::size_t serialized_size(const Mesh& mesh);
[[nodiscard]] std::vector<std::uint8_t> serialize(const Mesh& mesh);
// Same bytes into a reused buffer (resized to fit).
void serialize_into(const Mesh& mesh, std::vector<std::uint8_t>& out);
// Same bytes to `out`, which must hold serialized_size(mesh) bytes (lets a caller
// place the mesh inside a larger buffer without a copy).
void serialize_to(const Mesh& mesh, std::uint8_t* out);
// Rebuilds the mesh; any malformed input gives an error naming the byte offset and
// the field ("mesh bytes at offset 61: half-edge 2 next: id 900 out of range (12
// slots)"). Allocates no more than the input's size justifies; the result passes
// validate(): the decoded arrays go through validate_records (mesh/validate.h, the
// same bounds-checked checks), and a violation reads as validate()'s first ("mesh
// bytes: structure: half-edge 3: mate(mate) is invalid, expected 3"). The state hash's
// chunk cache is filled from the bytes read (seed_state_hash), so the first
// state_hash() of a restored mesh only hashes the manifest.
[[nodiscard]] base::Result<Mesh> deserialize(std::span<const std::uint8_t> bytes);
// The same, building the result in `spare`'s memory (its record arrays keep their
// capacity), so a replica that restores again and again does not fault in fresh pages
// each time. `spare`'s state is discarded either way.
[[nodiscard]] base::Result<Mesh> deserialize(std::span<const std::uint8_t> bytes, Mesh&& spare);

// Record encoders, shared with mesh/state_hash (out must hold the record size).
void encode_header(const Mesh& mesh, std::uint8_t* out);
void encode_vertex(const Mesh::VertexRec& r, std::uint8_t* out);
void encode_halfedge(const Mesh::HalfEdgeRec& r, std::uint8_t* out);
void encode_face(const Mesh::FaceRec& r, std::uint8_t* out);

}  // namespace imc::mesh
