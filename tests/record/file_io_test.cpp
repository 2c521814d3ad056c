// Whole-file I/O and imc-master's session files: errors name the path, what failed and
// the system's reason (no invented "expected" parts, no offsets that do not exist).
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "record/file_io.h"
#include "record/session_files.h"

using namespace imc::record;

namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "file_io";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace

TEST_CASE("file io: a round trip through write_file and read_file") {
  const std::string path = scratch("round_trip.bin");
  const Bytes bytes{1, 2, 3, 0, 255};
  REQUIRE(write_file(path, bytes).ok());
  auto back = read_file(path);
  REQUIRE(back.ok());
  CHECK(back.value() == bytes);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_CASE("file io: a missing file, a file above the limit and an unwritable place") {
  const auto missing = read_file("/nonexistent/none.capture");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind() == imc::base::ErrorKind::io);
  CHECK(missing.error().message() ==
        "/nonexistent/none.capture: cannot open: No such file or directory");

  const std::string path = scratch("big.bin");
  REQUIRE(write_file(path, Bytes(100, 7)).ok());
  const auto big = read_file(path, 99);
  REQUIRE_FALSE(big.ok());
  CHECK(big.error().kind() == imc::base::ErrorKind::over_limit);
  CHECK(big.error().message() == path + ": larger than the 99 bytes a read takes");
  CHECK(read_file(path, 100).ok());

  const auto unwritable = write_file("/nonexistent/dir/out.capture", Bytes{1});
  REQUIRE_FALSE(unwritable.ok());
  CHECK(unwritable.error().message() ==
        "/nonexistent/dir/out.capture.tmp: cannot open for writing: No such file or directory");
}

TEST_CASE("session files: a path that cannot be opened is named; no path writes nothing") {
  SessionFiles none;
  REQUIRE(none.open("", "", CaptureInfo{}, 0, {}).ok());
  CHECK(none.finish().ok());

  SessionFiles bad;
  const auto opened = bad.open("/nonexistent/dir/s.capture", "", CaptureInfo{}, 0, {});
  REQUIRE_FALSE(opened.ok());
  CHECK(opened.error().message() == "/nonexistent/dir/s.capture: cannot open for writing");
}

TEST_CASE("session files: a bad event is reported by finish() with the file and the time") {
  const std::string capture = scratch("session.capture");
  SessionFiles files;
  REQUIRE(files.open(capture, "", CaptureInfo{}, 0, {}).ok());
  files.on_input(40000, false, "12 Target x\n");
  files.on_input(20000, false, "12 Target x\n");  // before the previous event
  files.on_input(60000, false, "12 Target x\n");
  const auto finished = files.finish();
  REQUIRE_FALSE(finished.ok());
  CHECK(finished.error().message() == capture +
                                          ": event at 20000 us: capture event 1: time_us: "
                                          "expected >= 40000, got 20000");
}
