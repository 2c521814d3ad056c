// Thesis Table 3.2: separators between senders in the receiver's merged inbox. A
// corrupt frame loses only its sender's data up to the next separator.
#include "protocol/separator.h"

#include <doctest/doctest.h>

using namespace imc::protocol;

namespace {

struct Collected {
  std::vector<std::pair<std::uint32_t, Command>> commands;
  std::vector<std::pair<std::uint32_t, std::string>> errors;
};

Collected run(const Bytes& merged, std::size_t chunk, SeparatedStreamDecoder& dec) {
  Collected out;
  for (std::size_t at = 0; at < merged.size(); at += chunk) {
    dec.feed({merged.data() + at, std::min(chunk, merged.size() - at)});
    while (auto e = dec.next()) {
      if (!e->frame.ok()) {
        out.errors.emplace_back(e->sender, e->frame.error().message());
        continue;
      }
      imc::base::Result<Command> c = decode_command(e->frame.value(), Limits{}, Peer::client);
      REQUIRE(c.ok());
      out.commands.emplace_back(e->sender, c.value());
    }
  }
  return out;
}

}  // namespace

TEST_CASE("frames split across segments of the same sender are reassembled") {
  const Bytes a = encode_frame(ReplicaStatus{10, 0xaa});
  const Bytes b = encode_frame(ReplicaStatus{20, 0xbb});
  Bytes merged;
  append_segment(merged, 1, {a.data(), 7});
  append_segment(merged, 2, b);
  append_segment(merged, 1, {a.data() + 7, a.size() - 7});
  for (std::size_t chunk : {std::size_t{1}, std::size_t{4}, merged.size()}) {
    SeparatedStreamDecoder dec;
    Collected got = run(merged, chunk, dec);
    REQUIRE(got.commands.size() == 2);
    CHECK(got.commands[0] == std::pair<std::uint32_t, Command>{2, ReplicaStatus{20, 0xbb}});
    CHECK(got.commands[1] == std::pair<std::uint32_t, Command>{1, ReplicaStatus{10, 0xaa}});
    CHECK(got.errors.empty());
    CHECK(dec.counters().segments == 3);
  }
}

TEST_CASE("a corrupt frame loses only the rest of its segment") {
  const Bytes good = encode_frame(SnapshotRequest{5});
  Bytes bad = encode_frame(SnapshotRequest{6});
  bad[4] = 0x40;  // unknown flag
  Bytes seg1 = bad;
  seg1.insert(seg1.end(), good.begin(), good.end());  // lost with the bad frame
  Bytes merged;
  append_segment(merged, 7, seg1);
  append_segment(merged, 8, good);  // another sender: untouched
  append_segment(merged, 7, good);  // same sender, next separator: decoded again
  SeparatedStreamDecoder dec;
  Collected got = run(merged, 3, dec);
  REQUIRE(got.errors.size() == 1);
  CHECK(got.errors[0] == std::pair<std::uint32_t, std::string>{
                             7, "frame at offset 4: flags: expected bits 0x03 only, got 64"});
  REQUIRE(got.commands.size() == 2);
  CHECK(got.commands[0].first == 8);
  CHECK(got.commands[1] == std::pair<std::uint32_t, Command>{7, SnapshotRequest{5}});
  CHECK(dec.counters().errors == 1);
  CHECK(dec.counters().frames == 2);
  CHECK(dec.counters().dropped_bytes == seg1.size());  // the bad frame and what followed it
}

TEST_CASE("offsets in a sender's errors count that sender's bytes only") {
  const Bytes good = encode_frame(SnapshotRequest{5});
  Bytes merged;
  append_segment(merged, 1, good);
  append_segment(merged, 2, good);
  append_segment(merged, 1, Bytes{0xff, 0xff, 0xff, 0x7f, 0});
  SeparatedStreamDecoder dec;
  Collected got = run(merged, merged.size(), dec);
  REQUIRE(got.errors.size() == 1);
  CHECK(got.errors[0].second == "frame at offset " + std::to_string(good.size()) +
                                    ": length 2147483647 exceeds max 16777216");
}

TEST_CASE("garbled separator and too many senders") {
  SeparatedStreamDecoder dec;
  Bytes merged;
  append_segment(merged, 1, encode_frame(SnapshotRequest{1}));
  const std::size_t at = merged.size();
  merged.insert(merged.end(), {3, 0, 0, 0, 0, 0, 0, 0, 0});
  Collected got = run(merged, merged.size(), dec);
  CHECK(got.commands.size() == 1);
  REQUIRE(got.errors.size() == 1);
  CHECK(got.errors[0] == std::pair<std::uint32_t, std::string>{
                             0xFFFFFFFFu, "separator at offset " + std::to_string(at) +
                                              ": marker: expected 0, got 3"});
  CHECK(dec.failed());

  Limits limits;
  limits.max_senders = 2;
  SeparatedStreamDecoder few(limits);
  Bytes m2;
  for (std::uint32_t s : {1u, 2u, 3u, 1u}) append_segment(m2, s, encode_frame(SnapshotRequest{s}));
  Collected got2 = run(m2, 5, few);
  REQUIRE(got2.errors.size() == 1);
  CHECK(got2.errors[0].second == "separator at offset 48: senders 3 exceeds max 2");
  CHECK(got2.commands.size() == 3);
  CHECK(few.counters().dropped_bytes == 15);
}
