// imc-tracksim's servers as a library (tracksim/net/serve.h), in this process: a motion
// served by time over loopback until --exit-after, and the errors of a capture that
// cannot be read and of an address that cannot be listened on.
#include "tracksim/net/serve.h"

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "protocol/net/tcp_client.h"
#include "protocol/tracking.h"
#include "tests/support/net_test_util.h"

using namespace imc;
using namespace imc::protocol;
using namespace imc::protocol::net;
using imc::protocol::net::test::run_until;

namespace {

tracksim::Motion still_motion() {
  auto m = tracksim::parse_motion(tracksim::MotionKind::script,
                                  "imc-tracksim-script 1\nglasses 0 pos 0 1.7 0.5\n"
                                  "glasses 1 pos 1 1.7 0.5\n",
                                  "still.track");
  REQUIRE_MESSAGE(m.ok(), m.error());
  return std::move(m.value());
}

}  // namespace

TEST_CASE("serve: a motion is served on a free port until --exit-after") {
  const tracksim::Motion motion = still_motion();
  std::atomic<std::uint16_t> port{0};
  std::string bound;
  tracksim::net::ServeOptions o;
  o.bind = "127.0.0.1";
  o.port = 0;
  o.exit_after_s = 1.5;
  o.on_listening = [&](const std::string& bind, std::uint16_t p) {
    bound = bind;
    port = p;
  };
  base::Status served = base::Error{base::ErrorKind::io, "test", {}, "not run"};
  std::thread server([&] { served = tracksim::net::serve_motion(o, motion, "still", false); });

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (port == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(port != 0);
  boost::asio::io_context io;
  LineReader reader;
  std::vector<std::string> lines;
  TcpClient client(io, {},
                   {nullptr,
                    [&](std::span<const std::uint8_t> b) {
                      reader.feed(as_text(b));
                      std::string l;
                      while (reader.next(l) == LineReader::Status::line) lines.push_back(l);
                    },
                    nullptr});
  REQUIRE(client.start("127.0.0.1", port).ok());
  REQUIRE(run_until(io, [&] { return client.is_connected(); }));
  client.send(make_shared_bytes(write_request({7})));
  REQUIRE(run_until(io, [&] { return lines.size() == 1; }));
  client.stop();
  server.join();
  CHECK(served.ok());
  CHECK(bound == "127.0.0.1");
  const auto reply = parse_reply(lines[0]);
  REQUIRE_MESSAGE(reply.ok(), reply.error());
  CHECK(reply->id == 7u);
  REQUIRE(reply->glasses);
  // The script interpolates a*(1-u) + b*u, which for a == b is 1.7 only to the last bits,
  // and u depends on when the request arrives.
  CHECK(reply->glasses->position[1] == doctest::Approx(1.7).epsilon(1e-12));
}

TEST_CASE("serve: what cannot be read or listened on is the error, and nothing is served") {
  bool listened = false;
  tracksim::net::ServeOptions o;
  o.on_listening = [&](const std::string&, std::uint16_t) { listened = true; };
  const auto missing = tracksim::net::serve_capture(o, "/nonexistent/none.capture");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message().rfind("/nonexistent/none.capture: ", 0) == 0);
  o.bind = "not an address";
  const auto bad_bind = tracksim::net::serve_motion(o, still_motion(), "still", false);
  CHECK_FALSE(bad_bind.ok());
  CHECK_FALSE(listened);
}
