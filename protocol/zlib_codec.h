// zlib helpers shared by frames and snapshot blobs. Inflate is capped: the caller
// states the exact decompressed size (already checked against Limits), the output
// grows with what the stream produces but never past that size, and any stream that
// would produce more, less, or is corrupt yields a base::Error instead. Pure functions,
// thread-safe. Not replicated.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/error.h"

namespace imc::protocol {

// Where a compressed region sits, for error messages.
struct ZlibSite {
  std::string context;       // "frame", "snapshot"
  std::uint64_t offset = 0;  // offset of the compressed bytes
  std::string field;         // "payload", "data"
};

[[nodiscard]] std::vector<std::uint8_t> deflate_bytes(std::span<const std::uint8_t> raw,
                                                      int level = 6);
// Stream framing: zlib (RFC 1950: header + adler32) or raw deflate (RFC 1951: no
// header, no checksum; for containers that verify their content otherwise, like the
// snapshot, whose state hash covers every byte).
enum class ZlibWrap : std::uint8_t { zlib, raw };
[[nodiscard]] std::vector<std::uint8_t> deflate_stream(std::span<const std::uint8_t> raw, int level,
                                                       ZlibWrap wrap);
// Exactly `expected_size` bytes out of one complete zlib stream that fills `compressed`.
[[nodiscard]] base::Result<std::vector<std::uint8_t>> inflate_exact(
    std::span<const std::uint8_t> compressed, std::uint32_t expected_size, const ZlibSite& site);
// The same check, inflating into caller-owned memory: exactly out.size() bytes out of
// one complete zlib stream that fills `compressed` (snapshot segments land in place).
[[nodiscard]] base::Status inflate_into(std::span<const std::uint8_t> compressed,
                                        std::span<std::uint8_t> out, const ZlibSite& site,
                                        ZlibWrap wrap = ZlibWrap::zlib);

}  // namespace imc::protocol
