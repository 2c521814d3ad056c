// imc-tracksim --window as a process: without a display (or in a headless build) it
// says why on stderr and exits 2 before listening; the window options need --window.
// With DISPLAY set (e.g. under xvfb-run) it also opens the window: the served frame is
// the keyboard drive's start pose, and the recorded script and the screenshot are written.
#include <doctest/doctest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "protocol/tracking.h"
#include "tests/support/child_process.h"
#include "tracksim/drive.h"

using namespace imc::protocol;
using namespace imc::tracksim;

namespace {

#ifndef IMC_TRACKSIM_PATH
#define IMC_TRACKSIM_PATH IMC_BINARY_DIR "/bin/imc-tracksim"
#endif

// imc-tracksim with stdout and stderr on pipes and the environment minus `drop`.
struct Run : imc::test::ChildProcess {
  Run(const std::vector<std::string>& args, const std::vector<std::string>& drop)
      : ChildProcess(IMC_TRACKSIM_PATH, args, {false, drop}), out(out_fd()), err(err_fd()) {}
  static std::string read(int fd, bool line, std::chrono::milliseconds limit) {
    return read_fd(fd, line, limit);
  }
  int out, err;
};

const std::vector<std::string> kNoDisplay{"DISPLAY", "WAYLAND_DISPLAY"};

// One "GET\n" to 127.0.0.1:port and its reply line ("" on failure), bounded.
std::string get_once(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string line;
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::write(fd, "GET\n", 4) == 4)
    line = Run::read(fd, true, std::chrono::milliseconds(5000));
  close(fd);
  return line;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("imc-tracksim --window: without a display it exits 2 with the reason, before listening") {
  Run run({"--window", "--port", "0", "--bind", "127.0.0.1", "--log-level", "warn"}, kNoDisplay);
  const std::string err = Run::read(run.err, false, std::chrono::milliseconds(10000));
  const std::string out = Run::read(run.out, false, std::chrono::milliseconds(1000));
  CHECK(run.wait_exit(std::chrono::milliseconds(5000)) == 2);
  CHECK(out.empty());
  INFO(err);
  // A render build fails in GLFW (no display), a headless one says it has no window.
  const bool glfw = err.rfind("imc-tracksim: --window: GLFW: cannot initialise", 0) == 0;
  const bool headless = err.rfind("imc-tracksim: --window: this build has no render/", 0) == 0;
  CHECK((glfw || headless));
}

TEST_CASE("imc-tracksim: the window options need --window, and --window excludes --dump") {
  {
    Run run({"--record-script", "/tmp/never-written.track"}, {});
    const std::string err = Run::read(run.err, false, std::chrono::milliseconds(5000));
    CHECK(run.wait_exit(std::chrono::milliseconds(5000)) != 0);
    CHECK(err.find("--record-script requires --window") != std::string::npos);
  }
  {
    Run run({"--window", "--dump"}, kNoDisplay);
    const std::string err = Run::read(run.err, false, std::chrono::milliseconds(5000));
    CHECK(run.wait_exit(std::chrono::milliseconds(5000)) != 0);
    CHECK(err.find("--dump excludes --window") != std::string::npos);
  }
  {
    Run run({"--window", "--script", "a.track", "--record-script", "b.track"}, kNoDisplay);
    const std::string err = Run::read(run.err, false, std::chrono::milliseconds(5000));
    CHECK(run.wait_exit(std::chrono::milliseconds(5000)) != 0);
    CHECK(err.find("--script excludes --record-script") != std::string::npos);
  }
}

TEST_CASE(
    "imc-tracksim --window: with a display it serves the drive's start pose, records it and a "
    "screenshot") {
  if (std::getenv("DISPLAY") == nullptr) {
    MESSAGE(
        "DISPLAY is not set: the window itself is not opened here (run under xvfb-run to check "
        "it)");
    return;
  }
  const std::string dir = IMC_BINARY_DIR;
  const std::string script = dir + "/tracksim_window_test.track",
                    shot = dir + "/tracksim_window_test.png";
  std::remove(script.c_str());
  std::remove(shot.c_str());
  Run run({"--window", "--port", "0", "--bind", "127.0.0.1", "--exit-after", "50", "--window-size",
           "320x200", "--record-script", script, "--screenshot", shot, "--log-level", "warn"},
          {});
  const std::string first = Run::read(run.out, true, std::chrono::milliseconds(30000));
  if (first.empty()) {
    const std::string err = Run::read(run.err, false, std::chrono::milliseconds(2000));
    if (err.rfind("imc-tracksim: --window: this build has no render/", 0) == 0) {
      CHECK(run.wait_exit(std::chrono::milliseconds(5000)) == 2);
      return;  // a headless build: nothing more to open
    }
    FAIL("no 'listening' line; stderr: " << err);
  }
  const auto colon = first.rfind(':');
  REQUIRE(colon != std::string::npos);
  const std::string reply = get_once(std::stoi(first.substr(colon + 1)));
  auto parsed = parse_reply(reply);
  INFO(reply);
  REQUIRE(parsed.ok());
  CHECK(parsed.value() == drive_frame(DriveState{}));  // no key is held under xvfb

  run.signal(SIGTERM);
  CHECK(run.wait_exit(std::chrono::milliseconds(20000)) == 0);
  auto recorded = TrackSimScript::parse(read_all(script), script);
  REQUIRE_MESSAGE(recorded.ok(), recorded.error());
  CHECK(recorded->sample(0.0).frame == drive_frame(DriveState{}));
  CHECK(recorded->sample(recorded->duration_s()).frame == drive_frame(DriveState{}));
  const std::string png = read_all(shot);
  REQUIRE(png.size() > 24);
  CHECK(png.substr(1, 3) == "PNG");
  // IHDR: big-endian width and height at bytes 16 and 20.
  auto be32 = [&png](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) |
           (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) |
           std::uint32_t(std::uint8_t(png[at + 3]));
  };
  CHECK(be32(16) == 320u);
  CHECK(be32(20) == 200u);
}
