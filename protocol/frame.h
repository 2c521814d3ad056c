// Length-prefixed frames of the TCP command stream (docs/wire/frames.md): a 5-byte
// header (u32 body length, u8 flags), then the body: the command bytes, deflated
// when at least Limits::compress_threshold long, optionally followed by an XXH3-64
// checksum. FrameDecoder splits frames out of byte chunks cut anywhere, mid-header
// included. One decoder per connection, single-threaded. Not on the replicated path.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "base/error.h"
#include "protocol/command.h"
#include "protocol/limits.h"

namespace imc::protocol {

inline constexpr std::size_t kFrameHeaderBytes = 5;
inline constexpr std::uint8_t kFrameCompressed = 0x01;  // body = u32 raw size + zlib stream
inline constexpr std::uint8_t kFrameChecksum = 0x02;    // body ends in XXH3-64 of what precedes
inline constexpr std::uint8_t kFrameKnownFlags = kFrameCompressed | kFrameChecksum;

struct FrameOptions {
  std::uint32_t compress_threshold = Limits{}.compress_threshold;  // 0 = never compress
  bool checksum = false;
  int zlib_level = 6;
};

// Appends one frame carrying `payload` (normally one encoded command). encode_frame
// never deflates a SNAPSHOT command again: its blob is compressed already.
void encode_frame_into(std::span<const std::uint8_t> payload, const FrameOptions& options,
                       std::vector<std::uint8_t>& out);
[[nodiscard]] std::vector<std::uint8_t> encode_frame(const Command& c,
                                                     const FrameOptions& options = {});

struct Frame {
  std::vector<std::uint8_t> payload;  // decompressed, checksum removed
  std::uint64_t offset = 0;           // stream offset of the frame header
  std::uint8_t flags = 0;
  std::uint32_t body_bytes = 0;  // on the wire, after the header
  bool operator==(const Frame&) const = default;
};

// Decodes the payload as one command; error offsets count from the frame body start
// (in decompressed bytes for a compressed frame).
[[nodiscard]] base::Result<Command> decode_command(const Frame& frame, const Limits& limits,
                                                   Peer sender);

class FrameDecoder {
 public:
  explicit FrameDecoder(Limits limits = {}, std::uint64_t start_offset = 0)
      : limits_(limits), offset_(start_offset) {}

  // Buffers bytes; call next() until it returns nothing before feeding more, so the
  // buffer never holds more than one frame plus one chunk. Ignored once failed.
  void feed(std::span<const std::uint8_t> bytes);
  // A complete frame, an error (the decoder then stays failed: a byte stream cannot
  // resynchronise), or nullopt when more bytes are needed. A header whose length is
  // over the limit is reported as soon as the header is complete.
  [[nodiscard]] std::optional<base::Result<Frame>> next();

  [[nodiscard]] bool failed() const { return failed_; }
  [[nodiscard]] std::uint64_t offset() const { return offset_; }  // next frame's offset
  [[nodiscard]] std::size_t buffered() const { return buf_.size() - head_; }
  [[nodiscard]] std::uint64_t dropped_bytes() const { return dropped_; }
  // Forgets buffered bytes and any failure; the next byte fed is at `offset`.
  void reset(std::uint64_t offset);

 private:
  Limits limits_;
  std::vector<std::uint8_t> buf_;
  std::size_t head_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t dropped_ = 0;
  bool failed_ = false;
};

}  // namespace imc::protocol
