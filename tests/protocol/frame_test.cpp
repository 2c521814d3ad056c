// Frames: round trip with and without compression/checksum, chunks split at every
// byte, and one test per malformed class with its exact error text.
#include "protocol/frame.h"

#include <doctest/doctest.h>

#include <xxhash.h>

#include "protocol/bytes.h"
#include "protocol/zlib_codec.h"

using namespace imc::protocol;

namespace {

std::vector<Command> sample_stream() {
  Action a;
  a.seq = 5;
  a.vertex_id = 77;
  a.position = {0.5f, 1.25f, -0.5f};
  return {SetEditMode{3, EditMode::sculpt}, a,
          LoadMesh{6, MeshFormat::ply, "big", Bytes(5000, 'x')},  // compressed
          InfoMessage{7, std::string(600, 'm'), {1, 1, 1, 1}, 0}, Reset{8}};
}

Bytes stream_of(const std::vector<Command>& cmds, FrameOptions options) {
  Bytes out;
  for (const Command& c : cmds) encode_frame_into(encode(c), options, out);
  return out;
}

std::vector<Command> decode_all(const Bytes& stream, std::size_t chunk) {
  FrameDecoder dec;
  std::vector<Command> got;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - at);
    dec.feed({stream.data() + at, n});
    while (auto f = dec.next()) {
      REQUIRE(f->ok());
      imc::base::Result<Command> c = decode_command(f->value(), Limits{}, Peer::server);
      REQUIRE(c.ok());
      got.push_back(c.value());
    }
  }
  CHECK(dec.buffered() == 0);
  CHECK(dec.offset() == stream.size());
  return got;
}

std::string first_error(const Bytes& stream, Limits limits = {}) {
  FrameDecoder dec(limits);
  dec.feed(stream);
  while (auto f = dec.next()) {
    if (!f->ok()) {
      CHECK(dec.failed());
      CHECK_FALSE(dec.next().has_value());  // stays failed
      return f->error().message();
    }
  }
  FAIL("no error");
  return "";
}

}  // namespace

TEST_CASE("frames survive chunks split anywhere, mid-header included") {
  const std::vector<Command> cmds = sample_stream();
  for (bool checksum : {false, true}) {
    const Bytes stream = stream_of(cmds, FrameOptions{512, checksum, 6});
    for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7},
                              std::size_t{64}, stream.size()}) {
      CAPTURE(chunk);
      CHECK(decode_all(stream, chunk) == cmds);
    }
  }
}

TEST_CASE("payloads at or above the threshold are deflated, smaller ones are not") {
  const Bytes small = encode_frame(Reset{1}, FrameOptions{512, false, 6});
  CHECK(small.size() == kFrameHeaderBytes + 18);
  CHECK(small[4] == 0);
  const Bytes big = encode_frame(LoadMesh{1, MeshFormat::ply, "", Bytes(5000, 0)});
  CHECK(big[4] == kFrameCompressed);
  CHECK(big.size() < 200);
  CHECK(load_u32(big.data()) == big.size() - kFrameHeaderBytes);
  CHECK(load_u32(big.data() + 5) == 2 + 16 + 1 + 4 + 4 + 5000);  // raw size
}

TEST_CASE("SNAPSHOT commands are not deflated twice") {
  const Bytes f = encode_frame(Snapshot{Bytes(5000, 1)});
  CHECK(f[4] == 0);
  CHECK(f.size() == kFrameHeaderBytes + 2 + 4 + 5000);
}

TEST_CASE("frame length over the limit is reported as soon as the header is complete") {
  Bytes s;
  encode_frame_into(Bytes(1827, 1), FrameOptions{0, false, 6}, s);  // one 1832-byte frame
  REQUIRE(s.size() == 1832);
  put_u32(s, 70000);  // next header; no body bytes follow
  s.push_back(0);
  Limits limits;
  limits.max_frame_bytes = 65536;
  CHECK(first_error(s, limits) == "frame at offset 1832: length 70000 exceeds max 65536");
}

TEST_CASE("truncated header and body wait for more bytes instead of failing") {
  const Bytes frame = encode_frame(Reset{1});
  FrameDecoder dec;
  dec.feed({frame.data(), 4});
  CHECK_FALSE(dec.next().has_value());
  dec.feed({frame.data() + 4, 6});
  CHECK_FALSE(dec.next().has_value());
  CHECK(dec.buffered() == 10);
  dec.feed({frame.data() + 10, frame.size() - 10});
  auto f = dec.next();
  REQUIRE(f.has_value());
  CHECK(f->ok());
}

TEST_CASE("unknown flag bits, short compressed body, bad checksum") {
  Bytes stream = encode_frame(Reset{1});
  stream[4] = 0x80;
  CHECK(first_error(stream) == "frame at offset 4: flags: expected bits 0x03 only, got 128");
  CHECK(first_error(Bytes{2, 0, 0, 0, kFrameCompressed, 0, 0}) ==
        "frame at offset 0: length: expected at least 4, got 2");
  Bytes checked = encode_frame(Reset{1}, FrameOptions{0, true, 6});
  checked[7] ^= 1;
  const std::uint64_t stored = load_u64(checked.data() + 23);
  const std::uint64_t actual = XXH3_64bits(checked.data() + 5, 18);
  CHECK(first_error(checked) == "frame at offset 23: bad checksum: stored " + hex64(stored) +
                                    ", computed " + hex64(actual));
}

TEST_CASE("corrupt zlib, decompressed size mismatch and zip bombs") {
  const Bytes raw(4000, 'a');
  Bytes z = deflate_bytes(raw);
  auto frame = [](std::uint32_t raw_size, const Bytes& zdata) {
    Bytes body;
    put_u32(body, raw_size);
    body.insert(body.end(), zdata.begin(), zdata.end());
    Bytes out;
    put_u32(out, static_cast<std::uint32_t>(body.size()));
    out.push_back(kFrameCompressed);
    out.insert(out.end(), body.begin(), body.end());
    return out;
  };
  Bytes corrupt = z;
  corrupt[0] = 0x00;  // not a zlib header
  CHECK(first_error(frame(4000, corrupt)) ==
        "frame at offset 9: corrupt zlib data in payload: incorrect header check");
  CHECK(
      first_error(frame(3000, z)) ==
      "frame at offset 9: decompressed size mismatch: header says 3000, data gives more than 3000");
  CHECK(first_error(frame(5000, z)) ==
        "frame at offset 9: decompressed size mismatch: header says 5000, data gives 4000");
  Bytes tail = z;
  tail.push_back(0);
  CHECK(first_error(frame(4000, tail)) ==
        "frame at offset 9: corrupt zlib data in payload: 1 bytes after the end of the stream");
  Bytes cut(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2));
  CHECK(first_error(frame(4000, cut))
            .starts_with(
                "frame at offset 9: corrupt zlib data in payload: stream ends early after "));
  // A bomb declares a modest size but inflates to far more: stopped at the cap.
  const Bytes bomb_raw(8u << 20, 0);
  const Bytes bomb = deflate_bytes(bomb_raw, 9);
  CHECK(bomb.size() < 20000);
  Limits limits;
  limits.max_decompressed_bytes = 1u << 20;
  CHECK(first_error(frame(8u << 20, bomb), limits) ==
        "frame at offset 5: raw size 8388608 exceeds max 1048576");
  CHECK(first_error(frame(1u << 20, bomb), limits) ==
        "frame at offset 9: decompressed size mismatch: header says 1048576, data gives more than "
        "1048576");
}

TEST_CASE("command errors inside a frame carry stream offsets") {
  Bytes stream = encode_frame(Reset{1});
  stream.resize(stream.size() - 3);
  stream[0] = 15;  // shorten the frame to match
  FrameDecoder dec;
  dec.feed(stream);
  auto f = dec.next();
  REQUIRE(f.has_value());
  REQUIRE(f->ok());
  CHECK(decode_command(f->value(), Limits{}, Peer::server).error().message() ==
        "RESET at offset 15: truncated body: need 8 bytes for pre_state_hash, 5 left");
  const Bytes shutdown = encode_frame(ServerShutdown{1});
  FrameDecoder from_client;
  from_client.feed(shutdown);
  auto g = from_client.next();
  REQUIRE(g.has_value());
  CHECK(decode_command(g->value(), Limits{}, Peer::client).error().message() ==
        "command at offset 5: server-only command SERVER_SHUTDOWN from a client");
}

TEST_CASE("a failed decoder drops what follows until reset, then decodes again") {
  FrameDecoder dec;
  dec.feed(Bytes{0xff, 0xff, 0xff, 0xff, 0});
  REQUIRE(dec.next().has_value());
  CHECK(dec.failed());
  const Bytes good = encode_frame(Reset{9});
  dec.feed(good);
  CHECK_FALSE(dec.next().has_value());
  CHECK(dec.dropped_bytes() == 5 + good.size());
  dec.reset(100);
  dec.feed(good);
  auto f = dec.next();
  REQUIRE(f.has_value());
  REQUIRE(f->ok());
  CHECK(f->value().offset == 100);
}
