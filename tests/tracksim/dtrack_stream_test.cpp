// imc-tracksim's DTrack output: the motion's frames as datagrams (counter, time,
// inverse room transform), dropped replies as lost datagrams, seeded duplicates and
// reordering, deterministic for a seed.
#include "tracksim/dtrack_stream.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "protocol/dtrack.h"
#include "tracksim/script.h"

using namespace imc;
using namespace imc::tracksim;

namespace {

TrackSimScript script(const std::string& body) {
  auto r = TrackSimScript::parse("imc-tracksim-script 1\n" + body, "test.track");
  REQUIRE(r.ok());
  return r.value();
}

const char* kWalk =
    "glasses 0 pos 0 1.7 0.5\nglasses 2 pos 1 1.7 -0.5\njoystick 0 pos 0.2 1.3 0\n"
    "joystick 2 pos 0.5 1.2 -0.4\npress 0.5 push_in\nrelease 1 push_in\ntrigger 1.2 1\n";

protocol::DtrackFrame parsed(const std::string& d) {
  auto r = protocol::parse_dtrack(d);
  REQUIRE(r.ok());
  CHECK(r->skipped_lines.empty());
  return r->frame;
}

}  // namespace

TEST_CASE("dtrack stream: one datagram per tick that maps back to the motion") {
  const TrackSimScript s = script(kWalk);
  DtrackStreamOptions o;
  o.frame_rate_hz = 50;
  o.first_frame = 4294967290u;                        // wraps during the run
  o.mapping.rotation = {1, 0, 0, 0, 0, 1, 0, -1, 0};  // DTrack z up
  o.mapping.translation_m = {0.0, 0.0, 1.0};
  DtrackStream stream(o);
  for (std::uint64_t k = 0; k < 100; ++k) {
    const protocol::SimSample sample = s.sample(stream.time_of(k));
    auto out = stream.tick(k, sample);
    REQUIRE(out.ok());
    REQUIRE(out->size() == 1);
    const protocol::DtrackFrame f = parsed(out->front());
    CHECK(f.frame_counter == static_cast<std::uint32_t>(4294967290u + k));
    CHECK(f.timestamp_s == k / 50.0);
    const protocol::TrackingFrame back = protocol::dtrack_to_tracking(o.mapping, f);
    REQUIRE(back.glasses);
    REQUIRE(back.joystick);
    for (int i = 0; i < 3; ++i) {
      CHECK(back.glasses->position[i] == doctest::Approx(sample.frame.glasses->position[i]));
      CHECK(back.joystick->position[i] == doctest::Approx(sample.frame.joystick->position[i]));
    }
    const protocol::JoystickButtons want =
        sample.frame.buttons.value_or(protocol::JoystickButtons{});
    CHECK(back.buttons->push_in == want.push_in);
    CHECK(back.buttons->trigger == (want.trigger >= 0.5 ? 1.0 : 0.0));
  }
  CHECK(stream.stats().datagrams == 100);
}

TEST_CASE("dtrack stream: a dropped reply is a lost datagram; a hidden glasses quality -1") {
  const TrackSimScript s =
      script(std::string(kWalk) + "hide reply 0.1 0.2\nhide glasses 0.3 0.4\n");
  DtrackStreamOptions o;
  o.frame_rate_hz = 100;
  DtrackStream stream(o);
  std::size_t sent = 0, untracked = 0;
  for (std::uint64_t k = 0; k < 50; ++k) {
    auto out = stream.tick(k, s.sample(stream.time_of(k)));
    REQUIRE(out.ok());
    sent += out->size();
    for (const auto& d : *out) {
      const protocol::DtrackFrame f = parsed(d);
      REQUIRE(f.find_body(0));
      untracked += f.find_body(0)->quality < 0.0;
    }
  }
  CHECK(stream.stats().dropped == 10);
  CHECK(sent == 40);
  CHECK(untracked == 10);
}

TEST_CASE("dtrack stream: seeded duplicates and reordering, the same for the same seed") {
  const TrackSimScript s = script(kWalk);
  auto run = [&](std::uint64_t seed) {
    DtrackStreamOptions o;
    o.faults = {100000, 100000, seed};  // 10 % each
    DtrackStream stream(o);
    std::vector<std::uint32_t> counters;
    for (std::uint64_t k = 0; k < 400; ++k) {
      auto out = stream.tick(k, s.sample(stream.time_of(k)));
      REQUIRE(out.ok());
      for (const auto& d : *out) counters.push_back(*parsed(d).frame_counter);
    }
    for (const auto& d : stream.flush()) counters.push_back(*parsed(d).frame_counter);
    CHECK(stream.stats().duplicated > 10);
    CHECK(stream.stats().reordered > 10);
    CHECK(counters.size() == 400 + stream.stats().duplicated);
    return counters;
  };
  const auto a = run(7);
  CHECK(a == run(7));
  CHECK(a != run(8));
  std::size_t backwards = 0, repeats = 0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    backwards += a[i] < a[i - 1];
    repeats += a[i] == a[i - 1];
  }
  CHECK(backwards > 10);
  CHECK(repeats > 10);
}
