// Snapshot blob: the master's whole replicated state for a (re)joining replica
// (DESIGN.md §5). Version 3 (version 2 is still read: the same layout without method 2):
// a 44-byte header (magic "IMCS", version, flags, sequence
// number, state hash, raw size, data size, segment count), a segment table and the
// segments: the raw bytes cut into pieces of at most 256 KiB, each stored, one raw
// deflate stream (RFC 1951, no adler32: the state hash covers every byte) of its own, or
// (version 3) its records split into columns (protocol/snapshot_columns.h) and then
// deflated (docs/wire/snapshot.md). Independent segments let the master
// keep the compressed form of what did not change since its last snapshot
// (SnapshotEncoder) and let the replica inflate each piece straight into place.
// The protocol knows nothing of meshes: the raw bytes are the caller's canonical
// serialisation and the hash is checked through a callback. The raw bytes are
// replicated state; this codec is not on the replicated path itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "base/error.h"
#include "protocol/limits.h"
#include "protocol/snapshot_columns.h"

namespace imc::protocol {

inline constexpr std::uint8_t kSnapshotMagic[4] = {'I', 'M', 'C', 'S'};
inline constexpr std::uint16_t kSnapshotVersion = 3;
inline constexpr std::uint16_t kSnapshotVersionSegments = 2;  // still read: methods 0 and 1
inline constexpr std::size_t kSnapshotHeaderBytes = 44;
inline constexpr std::size_t kSnapshotSegmentEntryBytes =
    9;  // u32 raw size, u32 data size, u8 method
inline constexpr std::size_t kSnapshotSegmentBytes = 256 * 1024;  // the encoder's piece size
// Segment methods.
inline constexpr std::uint8_t kSegmentStored = 0;
inline constexpr std::uint8_t kSegmentZlib = 1;  // raw deflate
// Version 3: u8 column count n, n column codes, u32 first record index, then the raw
// deflate stream of the records split into columns (split_columns).
inline constexpr std::uint8_t kSegmentColumns = 2;
// deflate never expands more than 1032:1, so a zlib segment claiming more is a lie
// found out before anything is allocated.
inline constexpr std::uint64_t kZlibMaxRatio = 1032;

struct SnapshotContents {
  std::uint64_t seq = 0;          // last command applied to the state
  std::uint64_t state_hash = 0;   // the caller's hash of `raw`
  std::vector<std::uint8_t> raw;  // canonical serialisation, uncompressed
  bool operator==(const SnapshotContents&) const = default;
};

// Hash of the raw bytes as the caller defines it (the Scene hash).
using SnapshotHasher = std::function<std::uint64_t(std::span<const std::uint8_t>)>;

// Encodes with zlib `zlib_level` (1 by default: 7x faster than level 6 on mesh-like
// data and within 1% of its size, bench/protocol_codec_bench.cpp). `cuts` are raw
// offsets where a new segment must start (the caller's section boundaries, so a
// section that grows does not shift the pieces of the next); offsets outside
// (0, raw size) or out of order are ignored. A segment that deflate does not shrink
// by 1/8 travels stored.
[[nodiscard]] std::vector<std::uint8_t> encode_snapshot(const SnapshotContents& s,
                                                        int zlib_level = 1,
                                                        std::span<const std::size_t> cuts = {});
// The same with the sections' record layouts: a section with columns is cut into
// segments of whole records (the largest multiple of its record size within 256 KiB)
// and each is split into columns before deflate (kSegmentColumns); a section that does
// not hold whole records, or a piece that does not shrink by 1/8, falls back as above.
// Sections follow the same rules as cuts (a begin out of order or range is ignored; a
// begin of 0 gives the first section's columns).
[[nodiscard]] std::vector<std::uint8_t> encode_snapshot(const SnapshotContents& s, int zlib_level,
                                                        std::span<const SnapshotSection> sections);

// The same bytes as encode_snapshot (bit for bit), remembering each segment's raw
// and encoded form: the next encode compresses only the segments whose raw bytes
// differ from the previous encode's segment at the same place (the same section and
// index in it). For the master, which answers every snapshot request of a session.
// Not thread-safe; holds about one raw and one encoded copy of the last snapshot.
class SnapshotEncoder {
 public:
  explicit SnapshotEncoder(int zlib_level = 1, std::size_t segment_bytes = kSnapshotSegmentBytes);
  [[nodiscard]] std::vector<std::uint8_t> encode(const SnapshotContents& s,
                                                 std::span<const std::size_t> cuts = {});
  [[nodiscard]] std::vector<std::uint8_t> encode(const SnapshotContents& s,
                                                 std::span<const SnapshotSection> sections);

  struct Stats {
    std::uint64_t segments_encoded = 0;  // deflated (or found incompressible) this time
    std::uint64_t segments_reused = 0;   // equal to the previous encode's, copied
  };
  [[nodiscard]] const Stats& last_stats() const { return last_; }

 private:
  struct Segment {
    std::vector<std::uint8_t> raw, data;
    std::vector<SnapshotColumn> columns;  // the layout it was encoded with
    std::uint8_t method = kSegmentStored;
  };
  int level_;
  std::size_t segment_bytes_;
  std::vector<std::vector<Segment>> parts_;  // [section][index in section]
  Stats last_;
};

// Checks magic, version (2 or 3), flags, sizes (raw size against
// max_snapshot_raw_bytes, the segment table against the data before allocating),
// inflates every segment to exactly its raw size (a column segment: its descriptor,
// whole records, then joined back), and when `hasher` is set checks the hash.
[[nodiscard]] base::Result<SnapshotContents> decode_snapshot(std::span<const std::uint8_t> blob,
                                                             const Limits& limits,
                                                             const SnapshotHasher& hasher = {});
// The same into `out`, whose raw buffer keeps its capacity (a replica restoring again
// writes into memory it already has). On error `out` holds nothing useful.
[[nodiscard]] base::Status decode_snapshot_into(std::span<const std::uint8_t> blob,
                                                const Limits& limits, SnapshotContents& out,
                                                const SnapshotHasher& hasher = {});

}  // namespace imc::protocol
