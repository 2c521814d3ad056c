// The chunk container: round trip, and one exact error per kind of damage.
#include <doctest/doctest.h>
#include <xxhash.h>

#include "protocol/bytes.h"
#include "record/chunk_file.h"

using namespace imc::record;

namespace {

constexpr Magic kTestMagic = {'T', 'E', 'S', 'T', 'F', 'I', 'L', 'E'};

Bytes two_chunks() {
  ChunkWriter w(kTestMagic, 3);
  const Bytes a{1, 2, 3, 4, 5};
  w.add(chunk_type("AAAA"), a);
  w.add(chunk_type("BBBB"), Bytes{});
  return w.take_bytes();
}

std::string error_of(const Bytes& file, int skip_chunks) {
  ChunkReader r(file, kTestMagic, 3, "test file");
  for (int i = 0; i < skip_chunks; ++i) {
    auto c = r.next();
    REQUIRE(c.ok());
    REQUIRE(c.value().has_value());
  }
  auto c = r.next();
  REQUIRE_FALSE(c.ok());
  return c.error().message();
}

// Builds a chunk by hand from the spec (docs/capture_format.md §2.2).
Bytes hand_chunk(std::uint32_t type, std::uint32_t index, const Bytes& stored, std::uint32_t raw) {
  Bytes out;
  imc::protocol::put_u32(out, type);
  imc::protocol::put_u32(out, index);
  imc::protocol::put_u32(out, static_cast<std::uint32_t>(stored.size()));
  imc::protocol::put_u32(out, raw);
  const std::uint64_t seed = XXH3_64bits(out.data(), 16);
  imc::protocol::put_u64(out, XXH3_64bits_withSeed(stored.data(), stored.size(), seed));
  out.insert(out.end(), stored.begin(), stored.end());
  return out;
}

}  // namespace

TEST_CASE("chunk file: chunks come back in order with their offsets and payloads") {
  const Bytes file = two_chunks();
  ChunkReader r(file, kTestMagic, 3, "test file");
  auto a = r.next();
  REQUIRE(a.ok());
  REQUIRE(a.value().has_value());
  CHECK(a.value()->type == chunk_type("AAAA"));
  CHECK(a.value()->index == 0);
  CHECK(a.value()->offset == kFileHeaderBytes);
  CHECK(a.value()->payload == Bytes{1, 2, 3, 4, 5});
  auto b = r.next();
  REQUIRE(b.ok());
  REQUIRE(b.value().has_value());
  CHECK(b.value()->index == 1);
  CHECK(b.value()->payload.empty());
  auto end = r.next();
  REQUIRE(end.ok());
  CHECK_FALSE(end.value().has_value());
  CHECK(r.offset() == file.size());
}

TEST_CASE("chunk file: the same content always gives the same bytes") {
  CHECK(two_chunks() == two_chunks());
}

TEST_CASE("chunk file: bad magic, version, flags and a short header") {
  Bytes file = two_chunks();
  Bytes other = file;
  other[4] = 'X';
  CHECK(error_of(other, 0) ==
        "test file at offset 0: magic: expected \"TESTFILE\", got \"TESTXILE\"");
  other = file;
  other[8] = 9;
  CHECK(error_of(other, 0) == "test file at offset 8: unsupported version: expected 3, got 9");
  other = file;
  other[12] = 1;
  CHECK(error_of(other, 0) == "test file at offset 12: flags: expected 0, got 1");
  other.assign(file.begin(), file.begin() + 5);
  CHECK(error_of(other, 0) ==
        "test file at offset 0: truncated header: need 16 bytes for file header, 5 left");
  other = file;
  other[0] = 0;
  CHECK(error_of(other, 0) ==
        "test file at offset 0: magic: expected \"TESTFILE\", got \"\\x00ESTFILE\"");
}

TEST_CASE("chunk file: truncation mid-header and mid-payload name the chunk and offset") {
  const Bytes file = two_chunks();
  const std::uint32_t stored0 = imc::protocol::load_u32(file.data() + 24);
  const std::size_t second = kFileHeaderBytes + kChunkHeaderBytes + stored0;
  Bytes cut(file.begin(), file.begin() + static_cast<long>(second) + 10);
  CHECK(error_of(cut, 1) == "test file chunk 1 at offset " + std::to_string(second) +
                                ": truncated header: need 24 bytes for chunk header, 10 left");
  cut.assign(file.begin(), file.begin() + 16 + 24 + 3);
  CHECK(error_of(cut, 0) == "test file chunk 0 at offset 16: truncated body: need " +
                                std::to_string(stored0) + " bytes for payload, 3 left");
}

TEST_CASE("chunk file: a flipped bit anywhere in a chunk fails its checksum") {
  const Bytes file = two_chunks();
  const std::uint32_t stored0 = imc::protocol::load_u32(file.data() + 24);
  for (std::size_t at : {std::size_t{16}, std::size_t{16 + 4}, std::size_t{16 + 12},
                         std::size_t{16 + 24}, std::size_t{16 + 24 + stored0 - 1}}) {
    Bytes bad = file;
    bad[at] ^= 0x10;
    const std::string msg = error_of(bad, 0);
    CHECK(msg.rfind("test file chunk 0 at offset 16: bad checksum: stored 0x", 0) == 0);
  }
  Bytes bad = file;
  bad[16 + 16] ^= 1;  // the stored checksum itself
  const std::uint64_t stored = imc::protocol::load_u64(bad.data() + 32);
  const std::uint64_t real = imc::protocol::load_u64(file.data() + 32);
  CHECK(error_of(bad, 0) == "test file chunk 0 at offset 16: bad checksum: stored " +
                                imc::protocol::hex64(stored) + ", computed " +
                                imc::protocol::hex64(real));
}

TEST_CASE("chunk file: oversize lengths are refused before anything is read") {
  const Bytes good = two_chunks();
  Bytes file(good.begin(), good.begin() + 16);
  const Bytes huge = hand_chunk(chunk_type("AAAA"), 0, Bytes{}, kMaxChunkBytes + 1);
  file.insert(file.end(), huge.begin(), huge.end());
  CHECK(error_of(file, 0) ==
        "test file chunk 0 at offset 16: raw size 67108865 exceeds max 67108864");
}

TEST_CASE("chunk file: zlib errors, size mismatches and a spliced index, with valid checksums") {
  const Bytes good = two_chunks();
  const Bytes header(good.begin(), good.begin() + 16);
  auto with = [&](const Bytes& chunk) {
    Bytes f = header;
    f.insert(f.end(), chunk.begin(), chunk.end());
    return f;
  };
  CHECK(error_of(with(hand_chunk(chunk_type("AAAA"), 0, Bytes{0x78, 0x9c, 0xff, 0xff}, 4)), 0) ==
        "test file chunk 0 at offset 16: corrupt zlib data in payload: invalid block type");
  CHECK(error_of(with(hand_chunk(chunk_type("AAAA"), 0, Bytes{1, 2, 3}, 4)), 0) ==
        "test file chunk 0 at offset 16: corrupt zlib data in payload: incorrect header check");

  // A real stream of 5 bytes declared as 4 and as 9.
  const Bytes real(good.begin() + 40,
                   good.begin() + 40 + imc::protocol::load_u32(good.data() + 24));
  CHECK(error_of(with(hand_chunk(chunk_type("AAAA"), 0, real, 4)), 0) ==
        "test file chunk 0 at offset 16: raw size mismatch: header says 4, data gives more than 4");
  CHECK(error_of(with(hand_chunk(chunk_type("AAAA"), 0, real, 9)), 0) ==
        "test file chunk 0 at offset 16: raw size mismatch: header says 9, data gives 5");
  CHECK(error_of(with(hand_chunk(chunk_type("AAAA"), 7, real, 5)), 0) ==
        "test file chunk 0 at offset 16: index: expected 0, got 7");
}

TEST_CASE("chunk file: after an error every later read returns it again") {
  Bytes file = two_chunks();
  file.resize(file.size() - 1);
  ChunkReader r(file, kTestMagic, 3, "test file");
  REQUIRE(r.next().ok());
  const auto first = r.next();
  REQUIRE_FALSE(first.ok());
  const auto again = r.next();
  REQUIRE_FALSE(again.ok());
  CHECK(again.error() == first.error());
}

TEST_CASE("chunk file: CountedBatch writes full batches, a partial one on flush, none when empty") {
  ChunkWriter w(kTestMagic, 3);
  CountedBatch batch(chunk_type("RECS"), 2);
  CHECK_FALSE(batch.flush(w));  // nothing pending: no chunk
  for (std::uint8_t v : {10, 11, 12}) {
    batch.records().push_back(v);
    CHECK(batch.added(w) == (v == 11));  // the second record fills the first chunk
  }
  CHECK(batch.flush(w));
  CHECK_FALSE(batch.flush(w));
  const Bytes file = w.take_bytes();
  ChunkReader r(file, kTestMagic, 3, "test file");
  const Bytes want[] = {{2, 0, 0, 0, 10, 11}, {1, 0, 0, 0, 12}};  // u32 count, then the records
  for (const Bytes& payload : want) {
    auto c = r.next();
    REQUIRE(c.ok());
    REQUIRE(c.value().has_value());
    CHECK(c.value()->type == chunk_type("RECS"));
    CHECK(c.value()->payload == payload);
  }
  auto end = r.next();
  REQUIRE(end.ok());
  CHECK_FALSE(end.value().has_value());
}

TEST_CASE("chunk file: a reader of a version range accepts each and names the range") {
  for (std::uint8_t v : {1, 2}) {
    ChunkWriter w(kTestMagic, v);
    w.add(chunk_type("AAAA"), Bytes{});
    ChunkReader r(w.bytes(), kTestMagic, 2, "test file", 1);
    auto c = r.next();
    REQUIRE(c.ok());
    CHECK(r.file_version() == v);
  }
  ChunkWriter w(kTestMagic, 3);
  ChunkReader r(w.bytes(), kTestMagic, 2, "test file", 1);
  auto c = r.next();
  REQUIRE_FALSE(c.ok());
  CHECK(c.error().message() == "test file at offset 8: unsupported version: expected 1..2, got 3");
}
