// The receiver's merged inbox of thesis Table 3.2: the server appends each chunk it
// reads from a connection behind a separator (marker 0, u32 sender id, u32 byte count),
// and SeparatedStreamDecoder splits the merged bytes back into per-sender frames.
// Each sender has its own FrameDecoder, so a frame may span several segments; a
// corrupt frame loses only the rest of its segment: decoding of that sender resumes at
// its next separator, and the other senders never notice. Single-threaded. Not replicated.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "protocol/frame.h"

namespace imc::protocol {

inline constexpr std::size_t kSeparatorBytes = 9;

// Appends a separator for `sender` followed by `data` (bytes as read from its socket).
void append_segment(std::vector<std::uint8_t>& merged, std::uint32_t sender,
                    std::span<const std::uint8_t> data);

struct SenderEvent {
  std::uint32_t sender = 0;
  base::Result<Frame> frame;  // a frame of that sender, or why its segment was dropped
};

struct SeparatedStreamCounters {
  std::uint64_t segments = 0;
  std::uint64_t frames = 0;
  std::uint64_t errors = 0;
  std::uint64_t dropped_bytes = 0;  // segment bytes skipped after an error
};

class SeparatedStreamDecoder {
 public:
  explicit SeparatedStreamDecoder(Limits limits = {}) : limits_(limits) {}

  // Call next() until it returns nothing before feeding more.
  void feed(std::span<const std::uint8_t> merged);
  // The next frame or per-sender error, or nullopt when more bytes are needed. A
  // garbled separator is an error with sender 0xFFFFFFFF after which the decoder
  // stays failed (the inbox itself is broken; that is a bug on the receiving side).
  [[nodiscard]] std::optional<SenderEvent> next();

  [[nodiscard]] const SeparatedStreamCounters& counters() const { return counters_; }
  [[nodiscard]] bool failed() const { return failed_; }

 private:
  struct SenderState {
    FrameDecoder frames;
    std::uint64_t stream_offset = 0;  // bytes of this sender seen so far
    bool skipping = false;            // error in the current segment: drop its rest
    std::uint64_t drops_counted = 0;  // frames.dropped_bytes() already in the counters
  };
  SenderState* sender_state(std::uint32_t sender);

  Limits limits_;
  std::vector<std::uint8_t> pending_;  // unconsumed merged bytes
  std::size_t head_ = 0;
  std::uint64_t merged_offset_ = 0;  // offset of pending_[head_] in the merged stream
  bool in_segment_ = false;
  std::uint32_t sender_ = 0;
  std::uint32_t segment_left_ = 0;
  std::map<std::uint32_t, SenderState> senders_;  // ordered: deterministic iteration
  SeparatedStreamCounters counters_;
  bool failed_ = false;
};

}  // namespace imc::protocol
