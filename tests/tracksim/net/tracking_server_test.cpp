// The tracking GET server over loopback, with a hand-driven clock: replies carry the
// frame of the script at the clock's time and the request's id; bad lines are counted
// and ignored; simulated dropouts leave a request unanswered.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "protocol/net/tcp_client.h"
#include "protocol/net/tracking_server.h"
#include "tests/support/net_test_util.h"
#include "tracksim/script.h"

using namespace imc::protocol;
using namespace imc::tracksim;
using namespace imc::protocol::net;
using imc::protocol::net::test::run_until;
using namespace std::chrono_literals;

namespace {

TrackSimScript script(const std::string& body) {
  auto r = TrackSimScript::parse("imc-tracksim-script 1\n" + body, "test.track");
  REQUIRE(r.ok());
  return r.value();
}

// A client that collects whole reply lines.
struct Collector {
  LineReader reader;
  std::vector<std::string> lines;
  void feed(std::span<const std::uint8_t> bytes) {
    reader.feed(as_text(bytes));
    std::string line;
    while (reader.next(line) == LineReader::Status::line) lines.push_back(line);
  }
};

}  // namespace

TEST_CASE("tracking server: GET is answered with the script's frame at the clock's time") {
  boost::asio::io_context io;
  ManualClock clock(std::chrono::seconds(1000));
  const TrackSimScript s = script(
      "glasses 0 pos 0 1.5 0\nglasses 2 pos 2 1.5 0\njoystick 0 pos 0 1 0\n"
      "press 1 push_in\nhide reply 3 4\n");
  TrackingServer server(io, clock, [&s](double t) { return s.sample(t); });
  REQUIRE(server.start("127.0.0.1", 0).ok());

  Collector c;
  TcpClient client(io, {}, {nullptr, [&](std::span<const std::uint8_t> b) { c.feed(b); }, nullptr});
  REQUIRE(client.start("127.0.0.1", server.port()).ok());
  REQUIRE(run_until(io, [&] { return client.is_connected() && server.session_count() == 1; }));

  clock.advance(500ms);  // t = 0.5
  client.send(make_shared_bytes("GET 41\n"));
  REQUIRE(run_until(io, [&] { return c.lines.size() == 1; }));
  auto r0 = parse_reply(c.lines[0]);
  REQUIRE(r0.ok());
  CHECK(r0->id == 41u);
  CHECK(r0->glasses->position == std::array<double, 3>{0.5, 1.5, 0});
  CHECK(r0->buttons->push_in == false);

  // Two requests in one chunk, split mid-line across two sends; no id on the second.
  clock.set(std::chrono::seconds(1000) + 1500ms);  // t = 1.5
  client.send(make_shared_bytes("GET 1\nGE"));
  client.send(make_shared_bytes("T\n"));
  REQUIRE(run_until(io, [&] { return c.lines.size() == 3; }));
  auto r1 = parse_reply(c.lines[1]);
  auto r2 = parse_reply(c.lines[2]);
  REQUIRE(r1.ok());
  REQUIRE(r2.ok());
  CHECK(r1->id == 1u);
  CHECK_FALSE(r2->id);
  CHECK(r2->glasses->position == std::array<double, 3>{1.5, 1.5, 0});
  CHECK(r2->buttons->push_in == true);
  CHECK(c.lines[2] ==
        "115 Target glasses [1.5,1.5,0][1,0,0,0] Target joystick [0,1,0][1,0,0,0] "
        "MarkerPos joy0 [0,0,0] MarkerPos joy1 [1,0,0]\n");

  // A garbled line is counted and ignored; the session stays and the next GET is answered.
  client.send(make_shared_bytes("POST /\nGET 7\n"));
  REQUIRE(run_until(io, [&] { return c.lines.size() == 4; }));
  CHECK(parse_reply(c.lines[3])->id == 7u);
  CHECK(server.stats().bad_requests == 1);

  // A dropped reply (hide reply 3 4): no answer to GET 8, then GET 9 at t = 4 is answered.
  clock.set(std::chrono::seconds(1003) + 200ms);
  client.send(make_shared_bytes("GET 8\n"));
  REQUIRE(run_until(io, [&] { return server.stats().skipped == 1; }));
  clock.set(std::chrono::seconds(1004));
  client.send(make_shared_bytes("GET 9\n"));
  REQUIRE(run_until(io, [&] { return c.lines.size() == 5; }));
  CHECK(parse_reply(c.lines[4])->id == 9u);
  CHECK(server.stats().requests == 6);
  CHECK(server.stats().replies == 5);
}

TEST_CASE("tracking server: answers any number of clients independently") {
  boost::asio::io_context io;
  ManualClock clock;
  const TrackSimScript s = script("glasses 0 pos 0 1.7 0\n");
  TrackingServer server(io, clock, [&s](double t) { return s.sample(t); });
  REQUIRE(server.start("127.0.0.1", 0).ok());
  std::vector<Collector> collectors(5);
  std::vector<std::unique_ptr<TcpClient>> clients;
  for (int i = 0; i < 5; ++i) {
    clients.push_back(std::make_unique<TcpClient>(
        io, ClientOptions{},
        ClientHandlers{nullptr, [&, i](std::span<const std::uint8_t> b) { collectors[i].feed(b); },
                       nullptr}));
    REQUIRE(clients.back()->start("127.0.0.1", server.port()).ok());
  }
  REQUIRE(run_until(io, [&] { return server.session_count() == 5; }));
  for (int i = 0; i < 5; ++i)
    clients[i]->send(make_shared_bytes(write_request({static_cast<std::uint32_t>(100 + i)})));
  REQUIRE(run_until(io, [&] {
    for (const auto& c : collectors)
      if (c.lines.empty()) return false;
    return true;
  }));
  for (int i = 0; i < 5; ++i) {
    REQUIRE(collectors[i].lines.size() == 1);
    CHECK(parse_reply(collectors[i].lines[0])->id == static_cast<std::uint32_t>(100 + i));
  }
  CHECK(server.stats().sessions == 5);
}
