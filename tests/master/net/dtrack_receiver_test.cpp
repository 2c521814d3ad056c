// DtrackReceiver over real loopback UDP, unicast and a multicast group: datagrams before
// start() are dropped, then every accepted frame reaches on_frame in counter order with
// its reply line, duplicated and reordered ones are dropped and counted, problems are
// logged. Bounded by run_until deadlines.
#include "master/net/dtrack_receiver.h"

#include <doctest/doctest.h>

#include <boost/asio/io_context.hpp>

#include <string>
#include <vector>

#include "protocol/net/udp.h"
#include "tests/support/net_test_util.h"

using namespace imc;
using imc::protocol::net::make_shared_bytes;
using imc::protocol::net::test::run_until;

namespace {

std::string datagram(std::uint32_t fr) {
  protocol::DtrackFrame f;
  f.frame_counter = fr;
  protocol::DtrackBody head;
  head.position_mm = {0.0, 1700.0, static_cast<double>(fr)};
  f.bodies = std::vector<protocol::DtrackBody>{head};
  return protocol::write_dtrack(f).value();
}

struct Received {
  std::vector<std::uint64_t> times;
  std::vector<std::string> lines;
  std::vector<std::string> log;
};

master::net::DtrackReceiverHandlers handlers(Received& r) {
  return {[&r](std::uint64_t t, const std::string& line, const protocol::TrackingFrame&) {
            r.times.push_back(t);
            r.lines.push_back(line);
          },
          [&r](const std::string& line) { r.log.push_back(line); },
          {}};
}

}  // namespace

TEST_CASE("dtrack receiver: unicast datagrams in a chosen order") {
  boost::asio::io_context io;
  master::net::DtrackReceiverOptions o;
  o.address = "127.0.0.1";
  o.port = 0;
  o.input.frame_rate_hz = 100;
  Received got;
  master::net::DtrackReceiver rx(io, o, handlers(got));
  REQUIRE(rx.open().ok());
  REQUIRE(rx.port() != 0);
  CHECK(rx.describe() == "127.0.0.1:" + std::to_string(rx.port()));
  protocol::net::UdpSender tx(io);
  REQUIRE(tx.open({{"127.0.0.1", rx.port()}}).ok());

  CHECK(tx.send(make_shared_bytes(datagram(1))));  // before start(): dropped
  REQUIRE(run_until(io, [&] { return rx.stats().before_start == 1; }));
  rx.start();
  for (std::uint32_t fr : {10u, 12u, 11u, 12u, 14u, 13u, 15u})
    CHECK(tx.send(make_shared_bytes(datagram(fr))));
  CHECK(tx.send(make_shared_bytes("fr 16\r\n6d 1 [0 1][1 2]\r\n")));  // a malformed line
  REQUIRE(run_until(io, [&] { return rx.stats().input.datagrams == 8; }));
  // Loopback keeps the order sent; the receiver keeps the counter order.
  CHECK(got.times == std::vector<std::uint64_t>{0, 20000, 40000, 50000, 60000});
  const auto& s = rx.stats().input;
  CHECK(s.late == 2);
  CHECK(s.duplicates == 1);
  CHECK(s.lost == 2);  // 11 and 13
  CHECK(s.malformed_lines == 1);
  CHECK(s.head_untracked == 1);  // frame 16's only 6d line was skipped
  REQUIRE(got.lines.size() == 5);
  CHECK(got.lines[0] == "37 Target glasses [0,1.7,0.01][1,0,0,0]\n");
  bool logged_bad_line = false;
  for (const auto& l : got.log) {
    logged_bad_line =
        logged_bad_line || l.rfind(
                               "dtrack 6d line (frame 16) at offset 17: expected 3 or 6 "
                               "values in the position of body 1 of 1, got 2 (from 127.0.0.1:",
                               0) == 0;
  }
  CHECK_MESSAGE(logged_bad_line, got.log.back());
  rx.stop();
}

TEST_CASE("dtrack receiver: a multicast group on the loopback interface") {
  boost::asio::io_context io;
  master::net::DtrackReceiverOptions o;
  o.address = "239.255.77.2";
  o.port = 0;
  o.multicast = "239.255.77.2";
  o.multicast_interface = "127.0.0.1";
  Received got;
  master::net::DtrackReceiver rx(io, o, handlers(got));
  REQUIRE(rx.open().ok());
  CHECK(rx.describe() ==
        "239.255.77.2:" + std::to_string(rx.port()) + " (multicast group 239.255.77.2)");
  rx.start();
  protocol::net::UdpSender tx(io);
  protocol::net::UdpSenderOptions so;
  so.multicast_ttl = 0;
  so.multicast_interface = "127.0.0.1";
  REQUIRE(tx.open({{"239.255.77.2", rx.port()}}, so).ok());
  for (std::uint32_t fr : {100u, 101u, 102u}) CHECK(tx.send(make_shared_bytes(datagram(fr))));
  REQUIRE(run_until(io, [&] { return got.times.size() == 3; }));
  CHECK(got.times == std::vector<std::uint64_t>{0, 16667, 33334});
}

TEST_CASE("dtrack receiver: open errors are values naming the address") {
  boost::asio::io_context io;
  master::net::DtrackReceiverOptions o;
  o.address = "1.2.3";
  Received got;
  master::net::DtrackReceiver bad(io, o, handlers(got));
  auto opened = bad.open();
  REQUIRE_FALSE(opened.ok());
  CHECK(opened.error().message().rfind("dtrack: udp receiver: bad address '1.2.3': ", 0) == 0);
  o.address = "0.0.0.0";
  o.multicast = "10.0.0.1";
  master::net::DtrackReceiver unicast_group(io, o, handlers(got));
  CHECK(unicast_group.open().error().message() ==
        "dtrack: udp receiver: '10.0.0.1' is not a multicast group");
}

TEST_CASE("dtrack receiver: a Flystick undo press reaches on_tool right after its frame") {
  boost::asio::io_context io;
  master::net::DtrackReceiverOptions o;
  o.address = "127.0.0.1";
  o.port = 0;
  o.input.mapping.buttons.undo = 5;
  std::vector<std::string> events;
  master::net::DtrackReceiverHandlers h;
  h.on_frame = [&](std::uint64_t t, const std::string&, const protocol::TrackingFrame&) {
    events.push_back("frame " + std::to_string(t));
  };
  h.on_tool = [&](room::ToolId tool) {
    events.push_back(tool == room::ToolId::undo ? "undo" : "other tool");
  };
  master::net::DtrackReceiver rx(io, o, h);
  REQUIRE(rx.open().ok());
  rx.start();
  protocol::net::UdpSender tx(io);
  REQUIRE(tx.open({{"127.0.0.1", rx.port()}}).ok());
  auto with_buttons = [](std::uint32_t fr, std::uint32_t buttons) {
    protocol::DtrackFrame f;
    f.frame_counter = fr;
    protocol::DtrackFlystick wand;
    wand.button_count = 6;
    wand.button_words = {buttons};
    wand.joystick = {0.0, 0.0};
    f.flysticks = protocol::DtrackFlysticks{1, {wand}};
    return protocol::write_dtrack(f).value();
  };
  for (std::uint32_t fr = 1; fr <= 4; ++fr)
    CHECK(tx.send(make_shared_bytes(with_buttons(fr, fr >= 2 ? 1u << 5 : 0u))));
  REQUIRE(run_until(io, [&] { return rx.stats().input.datagrams == 4; }));
  const long per = 16667;  // 60 Hz
  CHECK(events == std::vector<std::string>{"frame 0", "frame " + std::to_string(per), "undo",
                                           "frame " + std::to_string(2 * per),
                                           "frame " + std::to_string(3 * per)});
  rx.stop();
}
