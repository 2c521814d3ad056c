// The DTrack sender over loopback UDP: datagrams at the frame rate, counters from 0, the
// script's motion in them.
#include "tracksim/net/dtrack_sender.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "protocol/dtrack.h"
#include "protocol/net/shared_bytes.h"
#include "tests/support/net_test_util.h"
#include "tracksim/script.h"

using namespace imc;
using imc::protocol::net::test::run_until;

TEST_CASE("dtrack sender: datagrams at the frame rate over loopback") {
  auto script = tracksim::TrackSimScript::parse(
      "imc-tracksim-script 1\nglasses 0 pos 0 1.7 0.5\njoystick 0 pos 0.2 1.3 0\n", "t.track");
  REQUIRE(script.ok());
  boost::asio::io_context io;
  std::vector<std::string> got;
  protocol::net::UdpReceiver rx(io, [&](std::span<const std::uint8_t> d, const std::string&) {
    got.emplace_back(protocol::net::as_text(d));
  });
  REQUIRE(rx.open("127.0.0.1", 0).ok());
  protocol::net::SteadyClock clock;
  tracksim::net::DtrackSenderOptions o;
  o.port = rx.port();
  o.stream.frame_rate_hz = 200;
  tracksim::net::DtrackSender sender(
      io, clock, [&](double t) { return script.value().sample(t); }, o);
  REQUIRE(sender.start().ok());
  REQUIRE(run_until(io, [&] { return got.size() >= 10; }));
  sender.close();
  for (std::size_t i = 0; i < 10; ++i) {
    auto p = protocol::parse_dtrack(got[i]);
    REQUIRE(p.ok());
    CHECK(p->skipped_lines.empty());
    // A late loop may skip ticks, never reorder them.
    if (i > 0) {
      CHECK(*p->frame.frame_counter > *protocol::parse_dtrack(got[i - 1])->frame.frame_counter);
    }
    REQUIRE(p->frame.find_body(0));
    CHECK(p->frame.find_body(0)->position_mm[1] == doctest::Approx(1700.0));
  }
  CHECK(protocol::parse_dtrack(got[0])->frame.frame_counter == 0u);
  CHECK(sender.stats().stream.datagrams >= 10);
}
