// UDP SyncBuffer: fixed 128-byte layout, garbled datagrams rejected with a reason, and
// the receiver filter's verdicts (keep newest; stale, duplicate, out-of-order counted).
#include "protocol/sync_buffer.h"

#include <doctest/doctest.h>

#include "protocol/bytes.h"

using namespace imc::protocol;

namespace {

SyncBuffer pose(std::uint64_t seq, std::uint32_t epoch = 9) {
  SyncBuffer s;
  s.epoch = epoch;
  s.sequence = seq;
  s.eye_left = {-0.032f, 1.7f, 0.1f};
  s.eye_right = {0.032f, 1.7f, 0.1f};
  s.rotation = {0.9238795f, 0.f, 0.3826834f, 0.f};
  s.joystick_position = {0.2f, 1.2f, -0.4f};
  s.display_position = {0.2f, 1.2f, -0.9f};
  s.cursor_radius = 0.05f;
  return s;
}

}  // namespace

TEST_CASE("sync buffer round-trips in exactly 128 bytes") {
  const SyncBuffer s = pose(77);
  const Bytes d = encode_sync_buffer(s);
  REQUIRE(d.size() == kSyncBufferBytes);
  CHECK(d[0] == 'I');
  CHECK(load_u32(d.data() + 8) == 9);
  CHECK(load_u64(d.data() + 12) == 77);
  imc::base::Result<SyncBuffer> back = decode_sync_buffer(d);
  REQUIRE(back.ok());
  CHECK(back.value() == s);
}

TEST_CASE("garbled datagrams: size, magic, checksum, version") {
  const Bytes d = encode_sync_buffer(pose(1));
  CHECK(decode_sync_buffer({d.data(), 100}).error().message() ==
        "sync buffer: datagram size: expected 128, got 100");
  Bytes b = d;
  b[1] = 'X';
  CHECK(decode_sync_buffer(b).error().message() ==
        "sync buffer at offset 0: magic: expected 0x0000000042534d49, got 0x0000000042535849");
  b = d;
  b[50] ^= 0x10;
  CHECK(decode_sync_buffer(b).error().message().starts_with(
      "sync buffer at offset 120: bad checksum: stored "));
}

TEST_CASE("filter keeps the newest and tells stale, duplicate and out-of-order apart") {
  SyncFilter f;
  CHECK(f.accept(encode_sync_buffer(pose(10))) == SyncVerdict::accepted);
  CHECK(f.accept(encode_sync_buffer(pose(12))) == SyncVerdict::accepted);
  CHECK(f.accept(encode_sync_buffer(pose(11))) == SyncVerdict::out_of_order);
  CHECK(f.accept(encode_sync_buffer(pose(11))) == SyncVerdict::duplicate);
  CHECK(f.accept(encode_sync_buffer(pose(12))) == SyncVerdict::duplicate);
  CHECK(f.accept(encode_sync_buffer(pose(10))) == SyncVerdict::duplicate);
  CHECK(f.newest().sequence == 12);
  CHECK(f.accept(encode_sync_buffer(pose(200))) == SyncVerdict::accepted);
  CHECK(f.accept(encode_sync_buffer(pose(136))) == SyncVerdict::out_of_order);  // 64 behind
  CHECK(f.accept(encode_sync_buffer(pose(135))) == SyncVerdict::stale);         // 65 behind
  CHECK(f.accept(encode_sync_buffer(pose(12))) == SyncVerdict::stale);
  Bytes junk = encode_sync_buffer(pose(300));
  junk[20] ^= 1;
  CHECK(f.accept(junk) == SyncVerdict::garbled);
  REQUIRE(f.last_error());
  CHECK(f.last_error()->kind() == imc::base::ErrorKind::bad_checksum);
  CHECK(f.newest().sequence == 200);
  // A restarted master (new epoch) starts afresh even with a small sequence.
  CHECK(f.accept(encode_sync_buffer(pose(1, 10))) == SyncVerdict::accepted);
  CHECK(f.newest() == pose(1, 10));
  const SyncCounters want{4, 1, 2, 3, 2, 1};
  CHECK(f.counters() == want);
}

TEST_CASE("filter window shifts exactly at 64") {
  SyncFilter f;
  CHECK(f.accept(encode_sync_buffer(pose(100))) == SyncVerdict::accepted);
  CHECK(f.accept(encode_sync_buffer(pose(164))) == SyncVerdict::accepted);  // shift 64
  CHECK(f.accept(encode_sync_buffer(pose(100))) == SyncVerdict::duplicate);
  CHECK(f.accept(encode_sync_buffer(pose(101))) == SyncVerdict::out_of_order);
  CHECK(f.accept(encode_sync_buffer(pose(229))) == SyncVerdict::accepted);  // shift 65
  CHECK(f.accept(encode_sync_buffer(pose(165))) == SyncVerdict::out_of_order);
  CHECK(f.accept(encode_sync_buffer(pose(164))) == SyncVerdict::stale);
}
