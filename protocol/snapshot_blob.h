// Snapshot blob: the master's whole replicated state for a (re)joining replica
// (DESIGN.md §5). A 40-byte header (magic "IMCS", version, flags, sequence number,
// state hash, raw size, compressed size) and one zlib stream (docs/wire/snapshot.md).
// The protocol knows nothing of meshes: the raw bytes are the caller's canonical
// serialisation and the hash is checked through a callback. Pure functions. The raw
// bytes are replicated state; this codec is not on the replicated path itself.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "protocol/error.h"
#include "protocol/limits.h"

namespace imc::protocol {

inline constexpr std::uint8_t kSnapshotMagic[4] = {'I', 'M', 'C', 'S'};
inline constexpr std::uint16_t kSnapshotVersion = 1;
inline constexpr std::size_t kSnapshotHeaderBytes = 40;

struct SnapshotContents {
  std::uint64_t seq = 0;         // last command applied to the state
  std::uint64_t state_hash = 0;  // the caller's hash of `raw`
  std::vector<std::uint8_t> raw; // canonical serialisation, uncompressed
  bool operator==(const SnapshotContents&) const = default;
};

// Hash of the raw bytes as the caller defines it (the Scene hash).
using SnapshotHasher = std::function<std::uint64_t(std::span<const std::uint8_t>)>;

// zlib level 1 by default: 7x faster than level 6 on mesh-like data and within 1% of
// its size (bench/protocol_codec_bench.cpp, BM_SnapshotEncode).
[[nodiscard]] std::vector<std::uint8_t> encode_snapshot(const SnapshotContents& s,
                                                        int zlib_level = 1);
// Checks magic, version, flags, sizes (raw size against max_decompressed_bytes before
// allocating), inflates exactly raw size, and when `hasher` is set checks the hash.
[[nodiscard]] Result<SnapshotContents> decode_snapshot(std::span<const std::uint8_t> blob,
                                                       const Limits& limits,
                                                       const SnapshotHasher& hasher = {});

}  // namespace imc::protocol
