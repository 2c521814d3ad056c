// UDP SyncBuffer (thesis §3.6.2.2): the view-only pose datagram the master sends every
// ~10 ms: eyes, head rotation, joystick and cursor (display) pose, cursor radius, a
// sequence counter and the master's epoch, closed by an XXH3-64 checksum; fixed 128
// bytes (docs/wire/sync_buffer.md). SyncFilter is the receiver side: keep the newest,
// drop stale, duplicate, out-of-order and garbled datagrams, counting each.
// Plain values, single-threaded. Not replicated: it only moves cameras and the cursor.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "base/error.h"
#include "protocol/command.h"

namespace imc::protocol {

inline constexpr std::uint8_t kSyncMagic[4] = {'I', 'M', 'S', 'B'};
inline constexpr std::uint16_t kSyncVersion = 1;
inline constexpr std::size_t kSyncBufferBytes = 128;

struct SyncBuffer {
  std::uint32_t epoch = 0;     // chosen by the master at start; a new one resets filters
  std::uint64_t sequence = 0;  // +1 per datagram within an epoch
  Vec3 eye_left{};
  Vec3 eye_right{};
  Quat rotation{1, 0, 0, 0};  // head (glasses)
  Vec3 joystick_position{};
  Quat joystick_rotation{1, 0, 0, 0};
  Vec3 display_position{};  // where the cursor is drawn
  Quat display_rotation{1, 0, 0, 0};
  float cursor_radius = 0;
  bool operator==(const SyncBuffer&) const = default;
};

[[nodiscard]] std::vector<std::uint8_t> encode_sync_buffer(const SyncBuffer& s);
// Size, magic, version, reserved bytes and checksum are all checked.
[[nodiscard]] base::Result<SyncBuffer> decode_sync_buffer(std::span<const std::uint8_t> datagram);

enum class SyncVerdict : std::uint8_t { accepted, garbled, stale, duplicate, out_of_order };

struct SyncCounters {
  std::uint64_t accepted = 0;
  std::uint64_t garbled = 0;
  std::uint64_t stale = 0;
  std::uint64_t duplicate = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t epochs = 0;  // epoch changes seen (master restarts)
  bool operator==(const SyncCounters&) const = default;
};

// Keeps the newest pose. Within `window` below the newest sequence a datagram never
// seen is out_of_order and one already seen is duplicate; further below it is stale.
// A datagram of another epoch starts afresh (the master restarted).
class SyncFilter {
 public:
  static constexpr std::uint64_t kWindow = 64;

  SyncVerdict accept(std::span<const std::uint8_t> datagram);
  [[nodiscard]] bool has_pose() const { return has_pose_; }
  [[nodiscard]] const SyncBuffer& newest() const { return newest_; }
  [[nodiscard]] const SyncCounters& counters() const { return counters_; }
  // Why the last garbled datagram was refused; none before the first.
  [[nodiscard]] const std::optional<base::Error>& last_error() const { return last_error_; }

 private:
  SyncBuffer newest_;
  bool has_pose_ = false;
  std::uint64_t seen_ = 0;  // bit i: newest.sequence - 1 - i was seen
  SyncCounters counters_;
  std::optional<base::Error> last_error_;
};

}  // namespace imc::protocol
