// imc-master --operator-events FILE (record/lockstep.h read_operator_input): the
// joystick prompt and the operator events of a capture file, the intact part of a
// damaged one with the damage named, and the error of an unreadable one.
#include <doctest/doctest.h>

#include <filesystem>

#include "protocol/command.h"
#include "protocol/tracking.h"
#include "record/capture.h"
#include "record/chunk_file.h"
#include "record/file_io.h"
#include "record/lockstep.h"

using namespace imc::record;

namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "operator_input";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Capture gui_session() {
  imc::protocol::TrackingFrame frame;
  frame.glasses = imc::protocol::TrackedPose{};
  const std::string reply = imc::protocol::write_reply(frame).value();
  Capture c;
  c.info.tracking_rate_hz = 50;
  c.info.await_button = true;
  for (std::uint64_t i = 0; i < 120; ++i) {
    InputEvent e;
    e.time_us = i * 20000;
    e.reply = reply;
    c.events.push_back(e);
    if (i == 10 || i == 100) {
      InputEvent tool;
      tool.time_us = e.time_us;
      tool.kind = EventKind::operator_tool;
      tool.tool = static_cast<std::uint32_t>(i);
      c.events.push_back(tool);
    }
  }
  return c;
}

}  // namespace

TEST_CASE("operator input: the prompt and each event after its input frame") {
  const std::string path = scratch("gui.capture");
  REQUIRE(write_file(path, encode_capture(gui_session())).ok());
  auto input = read_operator_input(path);
  REQUIRE(input.ok());
  CHECK(input->await_button);
  CHECK_FALSE(input->damage);
  REQUIRE(input->events.size() == 2);
  CHECK(input->events[0].after_frames == 11);
  CHECK(input->events[0].event.tool == 10);
  CHECK(input->events[1].after_frames == 101);
}

TEST_CASE("operator input: a damaged file gives its intact chunks' events and the damage") {
  // Chunks: INFO, SCEN, EVTS (events 0-49, 50-99, 100-121), END; the second operator
  // event (index 102) is in the last EVTS chunk, which is cut short.
  Bytes bytes = encode_capture(gui_session(), 50);
  ChunkReader chunks(bytes, kCaptureMagic, kCaptureVersion, "capture");
  std::vector<std::uint64_t> at;
  while (auto c = chunks.next()) {
    if (!c.value()) break;
    at.push_back(c.value()->offset);
  }
  REQUIRE(at.size() == 6);
  bytes.resize(at[4] + 30);
  const std::string path = scratch("cut.capture");
  REQUIRE(write_file(path, bytes).ok());
  auto input = read_operator_input(path);
  REQUIRE(input.ok());
  REQUIRE(input->damage);
  CHECK(input->damage->message().rfind(path + ": capture chunk ", 0) == 0);
  REQUIRE(input->events.size() == 1);  // the second one was in the lost chunk
  CHECK(input->events[0].event.tool == 10);
}

TEST_CASE("operator input: an unreadable file or one without its header is an error") {
  CHECK(read_operator_input("/nonexistent/x.capture").error().message() ==
        "/nonexistent/x.capture: cannot open: No such file or directory");
  const std::string path = scratch("header.capture");
  REQUIRE(write_file(path, Bytes{'I', 'M', 'C'}).ok());
  CHECK(read_operator_input(path).error().message() ==
        path + ": capture at offset 0: truncated header: need 16 bytes for file header, 3 left");
}
