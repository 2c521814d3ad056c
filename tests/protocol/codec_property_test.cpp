// Seeded property tests over the codecs (the fuzzers go further, with clang only):
// random commands round-trip; random corruption of a framed stream never crashes and
// decodes the same however the bytes are chunked; every error has a message.
#include <doctest/doctest.h>

#include <random>

#include "protocol/frame.h"
#include "protocol/separator.h"

using namespace imc::protocol;

namespace {

Command random_command(std::mt19937& rng) {
  std::uniform_real_distribution<float> f(-2.f, 2.f);
  auto u32 = [&] { return static_cast<std::uint32_t>(rng()); };
  auto seq = [&] { return (std::uint64_t{u32()} << 32) | u32(); };
  switch (rng() % 6) {
    case 0: {
      Action a;
      a.seq = seq();
      a.pre_state_hash = seq();
      a.position = {f(rng), f(rng), f(rng)};
      a.vertex_id = u32();
      a.vertex_position = {f(rng), f(rng), f(rng)};
      a.vertex_degree = u32() % 12;
      a.phase = static_cast<DragPhase>(rng() % 4);
      a.sculpt = static_cast<SculptDirection>(rng() % 3);
      return a;
    }
    case 1:
      return SetColor{seq(), {f(rng), f(rng), f(rng), 1.f}, seq()};
    case 2:
      return InfoMessage{seq(), std::string(rng() % 40, 'a'), {}, u32(), seq()};
    case 3:
      return LoadMesh{seq(), MeshFormat::ply, "m", Bytes(rng() % 3000, 3), seq()};
    case 4:
      return DivergenceReport{seq(), {Category::modeller, 2}, {{"hash", "1", "2"}}};
    default:
      return ReplicaStatus{seq(), seq()};
  }
}

// Payloads or error texts, in order, for a stream fed in `chunk`-byte pieces.
std::vector<std::string> outcomes(const Bytes& stream, std::size_t chunk) {
  FrameDecoder dec;
  std::vector<std::string> out;
  for (std::size_t at = 0; at < stream.size(); at += chunk) {
    dec.feed({stream.data() + at, std::min(chunk, stream.size() - at)});
    while (auto fr = dec.next()) {
      if (!fr->ok()) {
        out.push_back(fr->error().message());
        continue;
      }
      imc::base::Result<Command> c = decode_command(fr->value(), Limits{}, Peer::client);
      out.push_back(c.ok() ? std::string(command_name(c.value())) : c.error().message());
    }
  }
  return out;
}

}  // namespace

TEST_CASE("seeded random commands round-trip through frames") {
  std::mt19937 rng(20261212);
  for (int i = 0; i < 500; ++i) {
    const Command c = random_command(rng);
    FrameDecoder dec;
    dec.feed(encode_frame(c, FrameOptions{256, (i % 2) == 0, 6}));
    auto fr = dec.next();
    REQUIRE(fr.has_value());
    REQUIRE(fr->ok());
    imc::base::Result<Command> back = decode_command(fr->value(), Limits{}, Peer::server);
    REQUIRE(back.ok());
    CHECK(back.value() == c);
  }
}

TEST_CASE("corrupted streams give the same outcome for every chunking, and never crash") {
  std::mt19937 rng(7);
  Bytes clean;
  for (int i = 0; i < 40; ++i)
    encode_frame_into(encode(random_command(rng)), FrameOptions{256, i % 3 == 0, 6}, clean);
  for (int round = 0; round < 200; ++round) {
    Bytes s = clean;
    for (int flips = 1 + static_cast<int>(rng() % 3); flips > 0; --flips) {
      s[rng() % s.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    const std::vector<std::string> whole = outcomes(s, s.size());
    CHECK(outcomes(s, 1 + rng() % 97) == whole);
    for (const std::string& o : whole) CHECK_FALSE(o.empty());
  }
}

TEST_CASE("separated stream: one sender's corruption never changes another's commands") {
  std::mt19937 rng(99);
  Bytes a_stream;
  Bytes b_stream;
  for (int i = 0; i < 20; ++i) {
    encode_frame_into(encode(ReplicaStatus{static_cast<std::uint64_t>(i), 1}), {}, a_stream);
    encode_frame_into(encode(ReplicaStatus{static_cast<std::uint64_t>(i), 2}), {}, b_stream);
  }
  for (int round = 0; round < 50; ++round) {
    Bytes bad_a = a_stream;
    bad_a[rng() % bad_a.size()] ^= 0xff;
    Bytes merged;
    std::size_t ia = 0;
    std::size_t ib = 0;
    while (ia < bad_a.size() || ib < b_stream.size()) {  // interleave random-sized chunks
      const std::size_t na = std::min<std::size_t>(1 + rng() % 40, bad_a.size() - ia);
      if (na > 0) append_segment(merged, 1, {bad_a.data() + ia, na});
      ia += na;
      const std::size_t nb = std::min<std::size_t>(1 + rng() % 40, b_stream.size() - ib);
      if (nb > 0) append_segment(merged, 2, {b_stream.data() + ib, nb});
      ib += nb;
    }
    SeparatedStreamDecoder dec;
    dec.feed(merged);
    std::vector<std::uint64_t> b_seqs;
    while (auto e = dec.next()) {
      if (e->sender != 2) continue;
      REQUIRE(e->frame.ok());
      imc::base::Result<Command> c = decode_command(e->frame.value(), Limits{}, Peer::client);
      REQUIRE(c.ok());
      b_seqs.push_back(std::get<ReplicaStatus>(c.value()).applied_seq);
    }
    REQUIRE(b_seqs.size() == 20);
    for (std::uint64_t i = 0; i < 20; ++i) CHECK(b_seqs[i] == i);
  }
}
