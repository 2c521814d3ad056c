// The real imc-tracksim program: started on a free port (--port 0, the port read from
// its stdout), asked with GET over loopback, stopped with SIGTERM; and its --dump output.
#include <doctest/doctest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "protocol/net/tcp_client.h"
#include "protocol/tracking.h"
#include "tests/support/child_process.h"
#include "tests/support/net_test_util.h"

using namespace imc::protocol;
using namespace imc::protocol::net;
using imc::protocol::net::test::run_until;

namespace {

#ifndef IMC_TRACKSIM_PATH
#define IMC_TRACKSIM_PATH IMC_BINARY_DIR "/bin/imc-tracksim"
#endif

// imc-tracksim with its stdout on a pipe; killed and reaped if the test fails early.
struct Child : imc::test::ChildProcess {
  explicit Child(const std::vector<std::string>& args, bool merge_stderr = false)
      : ChildProcess(IMC_TRACKSIM_PATH, args, {merge_stderr, {}}) {}
  std::string read(bool line, std::chrono::milliseconds limit) { return read_out(line, limit); }
};

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Sends GET <id> lines and collects whole replies.
std::vector<std::string> ask(std::uint16_t port, const std::vector<std::uint32_t>& ids) {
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
  for (std::uint32_t id : ids) client.send(make_shared_bytes(write_request({id})));
  run_until(
      io, [&] { return lines.size() == ids.size(); }, std::chrono::milliseconds(3000));
  return lines;
}

std::uint16_t port_from(const std::string& banner) {
  const std::string prefix = "imc-tracksim: listening on 127.0.0.1:";
  REQUIRE_MESSAGE(banner.rfind(prefix, 0) == 0, banner);
  return static_cast<std::uint16_t>(std::stoi(banner.substr(prefix.size())));
}

}  // namespace

TEST_CASE("imc-tracksim: serves a script on a free port and stops on SIGTERM") {
  const std::string script = std::string(IMC_BINARY_DIR) + "/tracksim_process_test.track";
  {
    std::ofstream f(script);
    f << "imc-tracksim-script 1\nglasses 0 pos 0 1.7 0.5\njoystick 0 pos 0.2 1.3 0.2 ypr 0 -20 0\n"
         "press 0 cursor_up\n";
  }
  Child child({"--port", "0", "--bind", "127.0.0.1", "--script", script, "--exit-after", "60",
               "--log-level", "warn"});
  const std::uint16_t port = port_from(child.read(true, std::chrono::milliseconds(10000)));
  const auto lines = ask(port, {77, 78});
  REQUIRE(lines.size() == 2);
  auto reply = parse_reply(lines[0]);
  INFO(lines[0]);
  REQUIRE(reply.ok());
  CHECK(reply->id == 77u);
  CHECK(reply->glasses->position == std::array<double, 3>{0, 1.7, 0.5});
  CHECK(reply->joystick->position == std::array<double, 3>{0.2, 1.3, 0.2});
  CHECK(reply->buttons->cursor_up);
  CHECK(parse_reply(lines[1])->id == 78u);
  REQUIRE(child.signal(SIGTERM));
  CHECK(child.wait_exit(std::chrono::milliseconds(5000)) == 0);
  std::remove(script.c_str());
}

TEST_CASE("imc-tracksim: the bundled default script answers with well-formed replies") {
  Child child({"--port", "0", "--bind", "127.0.0.1", "--exit-after", "60", "--log-level", "warn"});
  const std::uint16_t port = port_from(child.read(true, std::chrono::milliseconds(10000)));
  const auto lines = ask(port, {1, 2, 3, 4, 5, 6, 7, 8});
  REQUIRE(lines.size() >= 6);  // the default script drops a reply now and then (0.2 %)
  for (const auto& line : lines) {
    auto reply = parse_reply(line);
    INFO(line);
    REQUIRE(reply.ok());
    CHECK(reply->joystick);
    CHECK(reply->buttons);
  }
  REQUIRE(child.signal(SIGINT));
  CHECK(child.wait_exit(std::chrono::milliseconds(5000)) == 0);
}

TEST_CASE("imc-tracksim: --dump prints the default script's golden stream") {
  Child child({"--dump", "--rate", "50", "--duration", "10"});
  const std::string out = child.read(false, std::chrono::milliseconds(20000));
  CHECK(child.wait_exit(std::chrono::milliseconds(5000)) == 0);
  // The same bytes as tracksim_script_test's golden (500 ticks of default.track).
  CHECK(fnv1a(out) == 4402716360974694096ull);
}

TEST_CASE("imc-tracksim: a bad script is reported with its line, exit code 2") {
  const std::string script = std::string(IMC_BINARY_DIR) + "/tracksim_process_bad.track";
  {
    std::ofstream f(script);
    f << "imc-tracksim-script 1\n\ntrigger 1 2\n";
  }
  Child child({"--dump", "--script", script}, true);
  CHECK(child.read(false, std::chrono::milliseconds(10000)) ==
        "imc-tracksim: " + script + ":3: trigger value 2 is outside 0..1\n");
  CHECK(child.wait_exit(std::chrono::milliseconds(5000)) == 2);
  std::remove(script.c_str());
}
