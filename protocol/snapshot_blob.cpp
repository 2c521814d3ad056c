#include "protocol/snapshot_blob.h"

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

namespace imc::protocol {

std::vector<std::uint8_t> encode_snapshot(const SnapshotContents& s, int zlib_level) {
  const std::vector<std::uint8_t> z = deflate_bytes(s.raw, zlib_level);
  std::vector<std::uint8_t> out(kSnapshotMagic, kSnapshotMagic + 4);
  out.reserve(kSnapshotHeaderBytes + z.size());
  put_u16(out, kSnapshotVersion);
  put_u16(out, 0);  // flags, none defined
  put_u64(out, s.seq);
  put_u64(out, s.state_hash);
  put_u64(out, s.raw.size());
  put_u64(out, z.size());
  out.insert(out.end(), z.begin(), z.end());
  return out;
}

Result<SnapshotContents> decode_snapshot(std::span<const std::uint8_t> blob, const Limits& limits,
                                         const SnapshotHasher& hasher) {
  auto err = [](ErrorKind k, std::uint64_t at, std::string field, std::string expected,
                std::string got) {
    return Error{k, "snapshot", at, std::move(field), std::move(expected), std::move(got)};
  };
  if (blob.size() < kSnapshotHeaderBytes) {
    return err(ErrorKind::truncated_header, 0, "header", std::to_string(kSnapshotHeaderBytes),
               std::to_string(blob.size()));
  }
  const std::uint8_t* p = blob.data();
  for (int i = 0; i < 4; ++i) {
    if (p[i] != kSnapshotMagic[i]) {
      return err(ErrorKind::bad_value, 0, "magic", hex64(load_u32(kSnapshotMagic)),
                 hex64(load_u32(p)));
    }
  }
  const std::uint16_t version = load_u16(p + 4);
  if (version != kSnapshotVersion) {
    return err(ErrorKind::bad_version, 4, "version", std::to_string(kSnapshotVersion),
               std::to_string(version));
  }
  const std::uint16_t flags = load_u16(p + 6);
  if (flags != 0) return err(ErrorKind::bad_value, 6, "flags", "0", std::to_string(flags));
  SnapshotContents s;
  s.seq = load_u64(p + 8);
  s.state_hash = load_u64(p + 16);
  const std::uint64_t raw_size = load_u64(p + 24);
  const std::uint64_t z_size = load_u64(p + 32);
  if (raw_size > limits.max_decompressed_bytes) {
    return err(ErrorKind::over_limit, 24, "raw size", std::to_string(limits.max_decompressed_bytes),
               std::to_string(raw_size));
  }
  const std::uint64_t z_present = blob.size() - kSnapshotHeaderBytes;
  if (z_size != z_present) {
    return err(ErrorKind::size_mismatch, 32, "compressed size", std::to_string(z_size),
               std::to_string(z_present));
  }
  Result<std::vector<std::uint8_t>> raw =
      inflate_exact(blob.subspan(kSnapshotHeaderBytes), static_cast<std::uint32_t>(raw_size),
                    ZlibSite{"snapshot", kSnapshotHeaderBytes, "data"});
  if (!raw.ok()) return raw.error();
  s.raw = std::move(raw).value();
  if (hasher) {
    const std::uint64_t computed = hasher(s.raw);
    if (computed != s.state_hash) {
      return err(ErrorKind::bad_hash, 16, "state hash", hex64(s.state_hash), hex64(computed));
    }
  }
  return s;
}

}  // namespace imc::protocol
