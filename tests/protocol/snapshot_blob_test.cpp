// Snapshot blobs (version 2, segmented): round trip of a few MB, every header field
// and segment-table entry checked, sizes capped before allocation, the hash verified
// through the caller's callback, and the master's caching encoder bit-identical to
// the plain one while recompressing only changed segments.
#include "protocol/snapshot_blob.h"

#include <doctest/doctest.h>

#include <xxhash.h>

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

using namespace imc::protocol;

namespace {

std::uint64_t xxh(std::span<const std::uint8_t> raw) {
  return XXH3_64bits(raw.data(), raw.size());
}

SnapshotContents sample(std::size_t n) {
  SnapshotContents s;
  s.seq = 12345;
  s.raw.resize(n);
  std::uint32_t x = 1;
  for (std::uint8_t& b : s.raw) {  // compressible but not trivial
    x = x * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>((x >> 28) & 0x7);
  }
  s.state_hash = xxh(s.raw);
  return s;
}

void set_u32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::string error_of(const Bytes& blob, Limits limits = {}, SnapshotHasher h = {}) {
  imc::base::Result<SnapshotContents> r = decode_snapshot(blob, limits, h);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

}  // namespace

TEST_CASE("snapshot of 3 MB round-trips with hash verification") {
  const SnapshotContents s = sample(3u << 20);
  const Bytes blob = encode_snapshot(s);
  CHECK(blob.size() < s.raw.size());
  CHECK(load_u64(blob.data() + 8) == 12345);
  imc::base::Result<SnapshotContents> back = decode_snapshot(blob, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}

TEST_CASE("an empty state is a valid snapshot") {
  const SnapshotContents s = sample(0);
  imc::base::Result<SnapshotContents> back = decode_snapshot(encode_snapshot(s), Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}

TEST_CASE("snapshot header checks: truncated, magic, version, flags") {
  const Bytes blob = encode_snapshot(sample(100));
  CHECK(error_of(Bytes(blob.begin(), blob.begin() + 43)) ==
        "snapshot at offset 0: truncated header: need 44 bytes for header, 43 left");
  Bytes b = blob;
  b[0] = 'X';
  CHECK(error_of(b) ==
        "snapshot at offset 0: magic: expected 0x0000000053434d49, got 0x0000000053434d58");
  b = blob;
  b[4] = 3;
  CHECK(error_of(b) == "snapshot at offset 4: unsupported version: expected 2, got 3");
  b[4] = 1;  // the one-stream layout of version 1 is not read any more
  CHECK(error_of(b) == "snapshot at offset 4: unsupported version: expected 2, got 1");
  b = blob;
  b[6] = 1;
  CHECK(error_of(b) == "snapshot at offset 6: flags: expected 0, got 1");
}

TEST_CASE("snapshot sizes: over the limit before allocating, compressed and raw mismatches") {
  const Bytes blob = encode_snapshot(sample(5000));
  REQUIRE(load_u32(blob.data() + 40) == 1);  // one segment
  Limits small;
  small.max_decompressed_bytes = 4096;
  CHECK(error_of(blob, small) == "snapshot at offset 24: raw size 5000 exceeds max 4096");
  Bytes b = blob;
  b[24 + 7] = 0x40;  // raw size 2^62
  CHECK(error_of(b) == "snapshot at offset 24: raw size 4611686018427392904 exceeds max 67108864");
  b = blob;
  b.pop_back();
  CHECK(error_of(b) == "snapshot at offset 32: compressed size mismatch: header says " +
                           std::to_string(blob.size() - 44) + ", data gives " +
                           std::to_string(blob.size() - 45));
  b = blob;
  b[24] = static_cast<std::uint8_t>(b[24] + 1);  // raw size 5001, the segment still says 5000
  CHECK(error_of(b) ==
        "snapshot at offset 24: raw size mismatch: header says 5001, data gives segments of 5000");
  b[44] =
      static_cast<std::uint8_t>(b[44] + 1);  // and the segment says 5001 too: inflate finds 5000
  CHECK(error_of(b) ==
        "snapshot at offset 53: decompressed size mismatch: header says 5001, data gives 5000");
}

TEST_CASE("snapshot segment table: every entry checked against the bytes present") {
  const Bytes blob = encode_snapshot(sample(5000));
  const std::size_t z = load_u32(blob.data() + 48);
  CHECK(blob[52] == kSegmentZlib);
  Bytes b = blob;
  b[42] = 1;  // 65537 entries cannot fit
  CHECK(error_of(b) ==
        "snapshot at offset 44: truncated body: need 589833 bytes for segment table, " +
            std::to_string(blob.size() - 44) + " left");
  b = blob;
  b[52] = 7;
  CHECK(error_of(b) ==
        "snapshot at offset 52: segment 0 method: expected 0 (stored) or 1 (zlib), got 7");
  b = blob;
  b[52] = kSegmentStored;  // stored, but 5000 raw bytes from fewer
  CHECK(error_of(b) ==
        "snapshot at offset 44: segment 0 stored size mismatch: header says 5000, data gives " +
            std::to_string(z));
  // A raw size deflate cannot reach from that many bytes is refused before any allocation.
  b = blob;
  b[44 + 3] = 0x7f;
  b[24 + 3] = 0x7f;
  Limits big;
  big.max_decompressed_bytes = 0xFFFFFFFFu;
  const std::uint64_t claimed = load_u32(b.data() + 44);
  CHECK(error_of(b, big) ==
        "snapshot at offset 44: segment 0 raw size: expected at most 1032 x its " +
            std::to_string(z) + " zlib bytes, got " + std::to_string(claimed));
  b = blob;
  set_u32(b, 48, static_cast<std::uint32_t>(z - 1));  // the entry claims one byte less than follows
  CHECK(error_of(b) == "snapshot at offset 44: segment data size mismatch: header says " +
                           std::to_string(z - 1) + ", data gives " + std::to_string(z));
}

TEST_CASE("corrupt zlib data and bad state hash") {
  const SnapshotContents s = sample(5000);
  Bytes b = encode_snapshot(s);
  b[53] = 0xff;  // the first deflate block header: BTYPE 3 is reserved
  CHECK(error_of(b) == "snapshot at offset 53: corrupt zlib data in segment 0: invalid block type");
  const Bytes good = encode_snapshot(s);
  SnapshotHasher wrong = [](std::span<const std::uint8_t>) { return std::uint64_t{7}; };
  CHECK(error_of(good, Limits{}, wrong) == "snapshot at offset 16: bad state hash: header says " +
                                               hex64(s.state_hash) +
                                               ", content hashes to 0x0000000000000007");
  // Without a hasher the hash is carried, not checked.
  CHECK(decode_snapshot(good, Limits{}).ok());
}

TEST_CASE("segments: 256 KiB pieces that start at every cut; incompressible ones travel stored") {
  SnapshotContents s = sample(600000);
  const std::size_t cuts[] = {0,      1000,   1000,  500,
                              300000, 600000, 700000};  // out of order / range ignored
  const Bytes blob = encode_snapshot(s, 1, cuts);
  // [0,1000) [1000,263144) [263144,300000) [300000,562144) [562144,600000)
  REQUIRE(load_u32(blob.data() + 40) == 5);
  const std::uint32_t expected[] = {1000, 262144, 36856, 262144, 37856};
  for (std::size_t i = 0; i < 5; ++i) CHECK(load_u32(blob.data() + 44 + 9 * i) == expected[i]);
  imc::base::Result<SnapshotContents> back = decode_snapshot(blob, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);

  std::uint32_t x = 7;  // random bytes: deflate cannot shrink them
  for (std::size_t i = 0; i < 1000; ++i) {
    x = x * 1664525u + 1013904223u;
    s.raw[i] = static_cast<std::uint8_t>(x >> 24);
  }
  s.state_hash = xxh(s.raw);
  const Bytes mixed = encode_snapshot(s, 1, cuts);
  CHECK(mixed[44 + 8] == kSegmentStored);
  CHECK(mixed[44 + 9 + 8] == kSegmentZlib);
  back = decode_snapshot(mixed, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}

TEST_CASE("SnapshotEncoder: bit-identical to encode_snapshot, recompresses only what changed") {
  SnapshotContents s = sample(1u << 20);
  std::vector<std::size_t> cuts = {4096, 700000};
  SnapshotEncoder enc;
  CHECK(enc.encode(s, cuts) == encode_snapshot(s, 1, cuts));
  CHECK(enc.last_stats().segments_encoded == 6);  // 1 + 3 + 2
  CHECK(enc.last_stats().segments_reused == 0);
  ++s.seq;
  CHECK(enc.encode(s, cuts) == encode_snapshot(s, 1, cuts));
  CHECK(enc.last_stats().segments_encoded == 0);
  CHECK(enc.last_stats().segments_reused == 6);
  s.raw[300000] ^= 1;  // one byte in the second section's second segment
  s.state_hash = xxh(s.raw);
  const Bytes one = enc.encode(s, cuts);
  CHECK(enc.last_stats().segments_encoded == 1);
  CHECK(one == encode_snapshot(s, 1, cuts));
  // The middle section grows by 100 bytes: the last section's segments still match.
  s.raw.insert(s.raw.begin() + 600000, 100, std::uint8_t{3});
  cuts[1] += 100;
  s.state_hash = xxh(s.raw);
  const Bytes grown = enc.encode(s, cuts);
  CHECK(enc.last_stats().segments_encoded == 1);  // the middle section's last segment
  CHECK(grown == encode_snapshot(s, 1, cuts));
  imc::base::Result<SnapshotContents> back = decode_snapshot(grown, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}
