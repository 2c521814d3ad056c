#include "protocol/sync_buffer.h"

#include <xxhash.h>

#include "protocol/bytes.h"

namespace imc::protocol {

using base::ErrorKind;
namespace {

constexpr std::size_t kChecksumAt = kSyncBufferBytes - 8;
static_assert(20 + 25 * 4 == kChecksumAt, "header + 25 floats, then the checksum");

// Layout after the 20-byte header (magic, version, reserved, epoch, sequence).
template <class S>
void pose_fields(S& s, SyncBuffer& b) {
  for (float& x : b.eye_left) s.f32("eye_left", x);
  for (float& x : b.eye_right) s.f32("eye_right", x);
  for (float& x : b.rotation) s.f32("rotation", x);
  for (float& x : b.joystick_position) s.f32("joystick_position", x);
  for (float& x : b.joystick_rotation) s.f32("joystick_rotation", x);
  for (float& x : b.display_position) s.f32("display_position", x);
  for (float& x : b.display_rotation) s.f32("display_rotation", x);
  s.f32("cursor_radius", b.cursor_radius);
}

}  // namespace

std::vector<std::uint8_t> encode_sync_buffer(const SyncBuffer& s) {
  std::vector<std::uint8_t> out(kSyncMagic, kSyncMagic + 4);
  out.reserve(kSyncBufferBytes);
  put_u16(out, kSyncVersion);
  put_u16(out, 0);
  put_u32(out, s.epoch);
  put_u64(out, s.sequence);
  Writer w(out);
  pose_fields(w, const_cast<SyncBuffer&>(s));
  put_u64(out, XXH3_64bits(out.data(), kChecksumAt));
  return out;
}

base::Result<SyncBuffer> decode_sync_buffer(std::span<const std::uint8_t> d) {
  auto err = [](base::ErrorKind k, std::uint64_t at, std::string field, std::string expected,
                std::string got) {
    return base::Error{k,
                       "sync buffer",
                       base::at_offset(at),
                       std::move(field),
                       std::move(expected),
                       std::move(got)};
  };
  if (d.size() != kSyncBufferBytes) {
    return base::Error{ErrorKind::bad_value,
                       "sync buffer",
                       {},
                       "datagram size",
                       std::to_string(kSyncBufferBytes),
                       std::to_string(d.size())};
  }
  if (load_u32(d.data()) != load_u32(kSyncMagic)) {
    return err(ErrorKind::bad_value, 0, "magic", hex64(load_u32(kSyncMagic)),
               hex64(load_u32(d.data())));
  }
  const std::uint64_t stored = load_u64(d.data() + kChecksumAt);
  const std::uint64_t computed = XXH3_64bits(d.data(), kChecksumAt);
  if (stored != computed) {
    return err(ErrorKind::bad_checksum, kChecksumAt, "checksum", hex64(stored), hex64(computed));
  }
  const std::uint16_t version = load_u16(d.data() + 4);
  if (version != kSyncVersion) {
    return err(ErrorKind::bad_version, 4, "version", std::to_string(kSyncVersion),
               std::to_string(version));
  }
  SyncBuffer b;
  Reader r(d.subspan(0, kChecksumAt), "sync buffer", 0, Limits{});
  std::uint32_t magic = 0;
  std::uint16_t v = 0;
  std::uint16_t reserved = 0;
  r.u32("magic", magic);
  r.u16("version", v);
  r.u16("reserved", reserved);
  if (reserved != 0) return err(ErrorKind::bad_value, 6, "reserved", "0", std::to_string(reserved));
  r.u32("epoch", b.epoch);
  r.u64("sequence", b.sequence);
  pose_fields(r, b);
  return b;
}

SyncVerdict SyncFilter::accept(std::span<const std::uint8_t> datagram) {
  base::Result<SyncBuffer> r = decode_sync_buffer(datagram);
  if (!r.ok()) {
    last_error_ = r.error();
    ++counters_.garbled;
    return SyncVerdict::garbled;
  }
  const SyncBuffer& b = r.value();
  if (has_pose_ && b.epoch != newest_.epoch) {
    ++counters_.epochs;
    has_pose_ = false;
  }
  if (!has_pose_ || b.sequence > newest_.sequence) {
    if (has_pose_) {
      const std::uint64_t shift = b.sequence - newest_.sequence;
      // Old newest becomes bit shift-1; older bits move up by shift.
      if (shift > kWindow) {
        seen_ = 0;
      } else {
        seen_ = (shift == kWindow ? 0 : seen_ << shift) | (std::uint64_t{1} << (shift - 1));
      }
    } else {
      seen_ = 0;
    }
    newest_ = b;
    has_pose_ = true;
    ++counters_.accepted;
    return SyncVerdict::accepted;
  }
  if (b.sequence == newest_.sequence) {
    ++counters_.duplicate;
    return SyncVerdict::duplicate;
  }
  const std::uint64_t behind = newest_.sequence - b.sequence;  // >= 1
  if (behind > kWindow) {
    ++counters_.stale;
    return SyncVerdict::stale;
  }
  const std::uint64_t bit = std::uint64_t{1} << (behind - 1);
  if ((seen_ & bit) != 0) {
    ++counters_.duplicate;
    return SyncVerdict::duplicate;
  }
  seen_ |= bit;  // late but new: counted, not applied (an older pose is useless)
  ++counters_.out_of_order;
  return SyncVerdict::out_of_order;
}

}  // namespace imc::protocol
