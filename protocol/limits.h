// Bounds every decoder enforces before it allocates: frame size, decompressed size
// (zip bombs), string, blob and list lengths, number of senders in a merged stream.
// A plain value passed into each decoder; the defaults suit the DAVE set-up and every
// field may be lowered or raised by the caller. Not on the replicated path.
#pragma once

#include <cstdint>

namespace imc::protocol {

struct Limits {
  std::uint32_t max_frame_bytes = 16u << 20;         // frame body on the wire
  std::uint32_t max_decompressed_bytes = 64u << 20;  // any inflate output but a snapshot's
  // A snapshot's raw bytes (the whole Scene: 88.5 bytes per face, so 64 MiB stopped at
  // about 750k faces; 512 MiB is about 6M faces). Allocated only after the blob's own
  // sizes vouch for it (at most 1032 x the bytes received).
  std::uint32_t max_snapshot_raw_bytes = 512u << 20;
  std::uint32_t max_string_bytes = 4096;     // text fields (messages, build ids)
  std::uint32_t max_blob_bytes = 48u << 20;  // inline bytes (mesh files, images)
  std::uint32_t max_list_items = 256;        // list fields (divergence differences)
  std::uint32_t max_senders = 64;            // distinct ids in a separated stream
  std::uint32_t compress_threshold = 512;    // encoder: deflate payloads this big or more
};

}  // namespace imc::protocol
