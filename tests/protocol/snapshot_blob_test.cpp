// Snapshot blobs (version 3, segmented; version 2 still read): round trip of a few MB,
// every header field and segment-table entry checked, sizes capped before allocation,
// the hash verified through the caller's callback, the master's caching encoder
// bit-identical to the plain one while recompressing only changed segments, and the
// column segments (records split into predicted byte planes) exact and checked.
#include "protocol/snapshot_blob.h"

#include <doctest/doctest.h>

#include <xxhash.h>

#include <cstring>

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
  CHECK(load_u16(b.data() + 4) == 3);
  b[4] = 4;
  CHECK(error_of(b) == "snapshot at offset 4: unsupported version: expected 2 or 3, got 4");
  b[4] = 1;  // the one-stream layout of version 1 is not read any more
  CHECK(error_of(b) == "snapshot at offset 4: unsupported version: expected 2 or 3, got 1");
  b = blob;
  b[6] = 1;
  CHECK(error_of(b) == "snapshot at offset 6: flags: expected 0, got 1");
}

TEST_CASE("snapshot sizes: over the limit before allocating, compressed and raw mismatches") {
  const Bytes blob = encode_snapshot(sample(5000));
  REQUIRE(load_u32(blob.data() + 40) == 1);  // one segment
  Limits small;
  small.max_snapshot_raw_bytes = 4096;
  CHECK(error_of(blob, small) == "snapshot at offset 24: raw size 5000 exceeds max 4096");
  Bytes b = blob;
  b[24 + 7] = 0x40;  // raw size 2^62
  CHECK(error_of(b) == "snapshot at offset 24: raw size 4611686018427392904 exceeds max 536870912");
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
        "snapshot at offset 52: segment 0 method: expected 0 (stored), 1 (zlib) or 2 (columns), "
        "got 7");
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
  big.max_snapshot_raw_bytes = 0xFFFFFFFFu;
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

namespace {

// Mesh-like records of 13 bytes: a float that drifts, an id that follows the index,
// an id that counts up and a flag byte.
const std::vector<SnapshotColumn> kColumns = {{4, ColumnOp::delta},
                                              {4, ColumnOp::delta_index},
                                              {4, ColumnOp::xor_prev},
                                              {1, ColumnOp::plain}};

SnapshotContents records(std::size_t n) {
  SnapshotContents s;
  s.seq = 77;
  std::uint32_t x = 3;
  float f = 0.25f;
  for (std::size_t i = 0; i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    f += static_cast<float>(x >> 24) * 1e-6f;
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32(s.raw, bits);
    put_u32(s.raw, static_cast<std::uint32_t>(i + (x >> 29)) - 2);
    put_u32(s.raw, static_cast<std::uint32_t>(i / 3) | (i % 97 == 0 ? 0xFFFFFFFFu : 0u));
    s.raw.push_back(static_cast<std::uint8_t>(i % 50 == 0));
  }
  s.state_hash = xxh(s.raw);
  return s;
}

}  // namespace

TEST_CASE("columns: split and join are exact inverses for every op and width") {
  std::vector<std::uint8_t> raw(9 * 1000);
  std::uint32_t x = 11;
  for (std::uint8_t& b : raw) {  // arbitrary bytes: every wrap and sign of the residuals
    x = x * 1664525u + 1013904223u;
    b = static_cast<std::uint8_t>(x >> 24);
  }
  for (std::uint8_t op = 0; op < kColumnOpCount; ++op) {
    const std::vector<SnapshotColumn> cols = {
        {4, static_cast<ColumnOp>(op)}, {1, static_cast<ColumnOp>(op)}, {4, ColumnOp::delta}};
    REQUIRE(record_bytes(cols) == 9);
    std::vector<std::uint8_t> planes(raw.size()), back(raw.size());
    split_columns(raw, cols, 0xFFFFFFF0u, planes.data());  // the index wraps too
    join_columns(planes, cols, 0xFFFFFFF0u, back.data());
    CHECK(back == raw);
    for (const SnapshotColumn& c : cols) {
      SnapshotColumn decoded;
      REQUIRE(column_from_code(column_code(c), decoded));
      CHECK(decoded == c);
    }
  }
  // Planes: byte 0 of every record's first column, then byte 1, ...
  const std::vector<SnapshotColumn> plain = {{4, ColumnOp::plain}, {1, ColumnOp::plain}};
  const std::uint8_t two[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::uint8_t planes[10];
  split_columns(two, plain, 0, planes);
  const std::uint8_t expected[] = {1, 6, 2, 7, 3, 8, 4, 9, 5, 10};
  CHECK(std::equal(planes, planes + 10, expected));
  SnapshotColumn c;
  CHECK_FALSE(column_from_code(0x02, c));  // width 2
  CHECK_FALSE(column_from_code(0x44, c));  // op 4
}

TEST_CASE("column segments: whole records per segment, smaller, exact, reused by the encoder") {
  const SnapshotContents s = records(60000);  // 780000 bytes
  // A section that does not hold whole records (779986 bytes from 14 on) falls back to
  // plain segments.
  const std::vector<SnapshotSection> odd = {{0, {}}, {14, kColumns}};
  const Bytes fallback = encode_snapshot(s, 1, odd);
  CHECK(fallback[44 + 9 + 8] == kSegmentZlib);
  CHECK(decode_snapshot(fallback, Limits{}, xxh).ok());
  // The 13-byte prefix alone, then 60000 records from 13 on.
  const std::vector<SnapshotSection> secs = {{0, {}}, {13, kColumns}};
  SnapshotContents t = s;
  t.raw.insert(t.raw.begin(), 13, std::uint8_t{9});  // now 60000 records from 13 on
  t.state_hash = xxh(t.raw);
  const Bytes blob = encode_snapshot(t, 1, secs);
  const std::size_t per = kSnapshotSegmentBytes / 13 * 13;  // 262139
  REQUIRE(load_u32(blob.data() + 40) == 4);                 // 13 + 262139 + 262139 + 255722
  CHECK(load_u32(blob.data() + 44 + 9) == per);
  CHECK(load_u32(blob.data() + 44 + 27) == 780000 - 2 * per);
  CHECK(blob[44 + 9 + 8] == kSegmentColumns);
  const std::size_t third_data =
      44 + 9 * 4 + load_u32(blob.data() + 48) + load_u32(blob.data() + 44 + 9 + 4);
  CHECK(blob[third_data] == 4);                               // 4 columns
  CHECK(load_u32(blob.data() + third_data + 5) == per / 13);  // first record index
  const std::vector<std::size_t> cuts = {13};
  CHECK(blob.size() * 2 < encode_snapshot(t, 1, cuts).size());
  imc::base::Result<SnapshotContents> back = decode_snapshot(blob, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == t);

  SnapshotEncoder enc;
  CHECK(enc.encode(t, secs) == blob);
  t.raw[13 + 13 * 30000] ^= 0x40;  // one record in the second column segment
  t.state_hash = xxh(t.raw);
  const Bytes changed = enc.encode(t, secs);
  CHECK(enc.last_stats().segments_encoded == 1);
  CHECK(changed == encode_snapshot(t, 1, secs));
  // The same bytes without the layout: the encoder does not reuse a column segment.
  CHECK(enc.encode(t, cuts) == encode_snapshot(t, 1, cuts));
  CHECK(enc.last_stats().segments_reused == 1);  // the 13-byte prefix
  back = decode_snapshot(changed, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == t);
}

TEST_CASE("column segments: a corrupt descriptor or stream names the segment and offset") {
  SnapshotContents s = records(1000);  // 13000 bytes, one column segment
  const std::vector<SnapshotSection> secs = {{0, kColumns}};
  const Bytes blob = encode_snapshot(s, 1, secs);
  REQUIRE(load_u32(blob.data() + 40) == 1);
  REQUIRE(blob[52] == kSegmentColumns);
  const std::size_t d = 53;  // the descriptor: count, 4 codes, u32 first index
  CHECK(blob[d] == 4);
  CHECK(blob[d + 1] == 0x14);
  CHECK(blob[d + 2] == 0x24);
  Bytes b = blob;
  b[d] = 0;
  CHECK(error_of(b) == "snapshot at offset 53: segment 0 column count: expected 1..16, got 0");
  b[d] = 17;
  CHECK(error_of(b) == "snapshot at offset 53: segment 0 column count: expected 1..16, got 17");
  b = blob;
  b[d + 3] = 0x42;
  CHECK(error_of(b) ==
        "snapshot at offset 56: segment 0 column 2: expected width 1 or 4 with op 0..3, got 0x42");
  b = blob;
  b[d + 4] = 0x14;  // the flag byte read as a 4-byte column: 16-byte records
  CHECK(error_of(b) ==
        "snapshot at offset 53: segment 0 raw size: expected whole 16-byte "
        "records, got 13000");
  b = blob;
  b[d + 9] = 0xff;  // the deflate stream's first block header: BTYPE 3 is reserved
  CHECK(error_of(b) == "snapshot at offset 62: corrupt zlib data in segment 0: invalid block type");
  b = blob;
  b[d + 1] = 0x04;  // plain instead of delta: a valid blob, other raw bytes, the hash says so
  CHECK(error_of(b, Limits{}, xxh).find("snapshot at offset 16: bad state hash: ") == 0);
  // A descriptor longer than the segment's data: a blob whose column segment holds 3 bytes.
  Bytes tiny = blob;
  tiny.resize(53 + 3);
  set_u32(tiny, 44 + 4, 3);  // data size 3
  set_u32(tiny, 44, 3);      // raw size 3 (within 1032 x 3)
  set_u32(tiny, 24, 3);
  tiny[24 + 4] = tiny[24 + 5] = tiny[24 + 6] = tiny[24 + 7] = 0;
  set_u32(tiny, 32, 9 + 3);
  CHECK(error_of(tiny) ==
        "snapshot at offset 53: truncated body: need 9 bytes for segment 0 columns, 3 left");
}

TEST_CASE("version 2 blobs still decode; column segments are version 3 only") {
  const SnapshotContents s = sample(600000);
  const std::vector<std::size_t> cuts = {1000, 300000};
  Bytes v2 = encode_snapshot(s, 1, cuts);  // stored and zlib segments: the version 2 layout
  v2[4] = 2;
  imc::base::Result<SnapshotContents> back = decode_snapshot(v2, Limits{}, xxh);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
  const SnapshotContents r = records(1000);
  Bytes cols = encode_snapshot(r, 1, std::vector<SnapshotSection>{{0, kColumns}});
  cols[4] = 2;
  CHECK(error_of(cols) ==
        "snapshot at offset 52: segment 0 method: expected 0 (stored) or 1 (zlib), got 2");
}
