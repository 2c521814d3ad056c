// Snapshot blobs: round trip of a few MB, every header field checked, sizes capped
// before allocation, and the hash verified through the caller's callback.
#include "protocol/snapshot_blob.h"

#include <doctest/doctest.h>

#include <xxhash.h>

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

using namespace imc::protocol;

namespace {

std::uint64_t xxh(std::span<const std::uint8_t> raw) { return XXH3_64bits(raw.data(), raw.size()); }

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

std::string error_of(const Bytes& blob, Limits limits = {}, SnapshotHasher h = {}) {
  Result<SnapshotContents> r = decode_snapshot(blob, limits, h);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

}  // namespace

TEST_CASE("snapshot of 3 MB round-trips with hash verification") {
  const SnapshotContents s = sample(3u << 20);
  const Bytes blob = encode_snapshot(s);
  CHECK(blob.size() < s.raw.size());
  CHECK(load_u64(blob.data() + 8) == 12345);
  Result<SnapshotContents> back = decode_snapshot(blob, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}

TEST_CASE("an empty state is a valid snapshot") {
  const SnapshotContents s = sample(0);
  Result<SnapshotContents> back = decode_snapshot(encode_snapshot(s), Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}

TEST_CASE("snapshot header checks: truncated, magic, version, flags") {
  const Bytes blob = encode_snapshot(sample(100));
  CHECK(error_of(Bytes(blob.begin(), blob.begin() + 39)) ==
        "snapshot at offset 0: truncated header: need 40 bytes for header, 39 left");
  Bytes b = blob;
  b[0] = 'X';
  CHECK(error_of(b) ==
        "snapshot at offset 0: magic: expected 0x0000000053434d49, got 0x0000000053434d58");
  b = blob;
  b[4] = 2;
  CHECK(error_of(b) == "snapshot at offset 4: unsupported version: expected 1, got 2");
  b = blob;
  b[6] = 1;
  CHECK(error_of(b) == "snapshot at offset 6: flags: expected 0, got 1");
}

TEST_CASE("snapshot sizes: over the limit before allocating, compressed and raw mismatches") {
  const Bytes blob = encode_snapshot(sample(5000));
  Limits small;
  small.max_decompressed_bytes = 4096;
  CHECK(error_of(blob, small) == "snapshot at offset 24: raw size 5000 exceeds max 4096");
  Bytes b = blob;
  b[24 + 7] = 0x40;  // raw size 2^62
  CHECK(error_of(b) == "snapshot at offset 24: raw size 4611686018427392904 exceeds max 67108864");
  b = blob;
  b.pop_back();
  CHECK(error_of(b) == "snapshot at offset 32: compressed size mismatch: header says " +
                           std::to_string(blob.size() - 40) + ", data gives " +
                           std::to_string(blob.size() - 41));
  b = blob;
  b[24] = static_cast<std::uint8_t>(b[24] + 1);  // raw size 5001
  CHECK(error_of(b) == "snapshot at offset 40: decompressed size mismatch: header says 5001, data gives 5000");
}

TEST_CASE("corrupt zlib data and bad state hash") {
  const SnapshotContents s = sample(5000);
  Bytes b = encode_snapshot(s);
  b[45] ^= 0xff;
  const std::string corrupt = error_of(b);
  CHECK(corrupt.starts_with("snapshot at offset 40: corrupt zlib data in data: "));
  const Bytes good = encode_snapshot(s);
  SnapshotHasher wrong = [](std::span<const std::uint8_t>) { return std::uint64_t{7}; };
  CHECK(error_of(good, Limits{}, wrong) == "snapshot at offset 16: bad state hash: header says " +
                                               hex64(s.state_hash) +
                                               ", content hashes to 0x0000000000000007");
  // Without a hasher the hash is carried, not checked.
  CHECK(decode_snapshot(good, Limits{}).ok());
}
