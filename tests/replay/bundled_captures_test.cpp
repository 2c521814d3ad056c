// The bundled captures (captures/README.md) are what the issue asks for: complete
// files of at least 60 s at 50 Hz with dropped replies, recorded from their scripts
// (re-recording a script gives the shipped bytes, so the files are reproducible).
#include <doctest/doctest.h>

#include <string>

#include "record/capture.h"
#include "record/file_io.h"
#include "replay/script_capture.h"
#include "tracksim/script.h"

using namespace imc::record;
using namespace imc::replay;

namespace {

struct Bundled {
  const char* name;
  double seconds;
};
constexpr Bundled kBundled[] = {{"blob_animal", 119},
                                {"landscape_paint", 62},
                                {"pipe_sketch", 62},
                                {"mixed_session", 68},
                                {"undo_session", 83}};

std::string path_of(const char* name, const char* ext) {
  return std::string(IMC_SOURCE_DIR) + "/captures/" + name + ext;
}

}  // namespace

TEST_CASE("bundled captures: complete, at least 60 s at 50 Hz, with dropped replies") {
  for (const Bundled& b : kBundled) {
    CAPTURE(b.name);
    auto bytes = read_file(path_of(b.name, ".capture"));
    REQUIRE(bytes.ok());
    const CaptureRead r = read_capture(bytes.value());
    REQUIRE(r.complete());
    CHECK(r.capture.info.tracking_rate_hz == 50);
    CHECK(r.capture.info.session_name == b.name);
    CHECK(r.capture.events.size() == static_cast<std::size_t>(b.seconds * 50));
    CHECK(r.capture.events.back().time_us >= 59980000);
    std::size_t timeouts = 0;
    for (const InputEvent& e : r.capture.events) timeouts += e.kind == EventKind::tracking_timeout;
    CHECK(timeouts > 0);
    CHECK(bytes.value().size() < 4u * 1024 * 1024);
  }
}

TEST_CASE("bundled captures: re-recording each script gives the shipped events") {
  for (const Bundled& b : kBundled) {
    CAPTURE(b.name);
    auto text = read_file(path_of(b.name, ".track"));
    REQUIRE(text.ok());
    const std::string script_text(text.value().begin(), text.value().end());
    auto script = imc::tracksim::TrackSimScript::parse(script_text, b.name);
    REQUIRE(script.ok());
    auto shipped_bytes = read_file(path_of(b.name, ".capture"));
    REQUIRE(shipped_bytes.ok());
    const CaptureRead shipped = read_capture(shipped_bytes.value());
    REQUIRE(shipped.complete());
    auto again = capture_from_script(script.value(), shipped.capture.info, b.seconds);
    REQUIRE(again.ok());
    CHECK(again.value().events == shipped.capture.events);
  }
}
