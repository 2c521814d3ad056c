// The bundled captures (captures/README.md) are what the issue asks for: complete
// files of at least 60 s at 50 Hz with dropped replies, recorded from their scripts
// (re-recording a script gives the shipped bytes, so the files are reproducible).
#include <doctest/doctest.h>

#include <string>

#include "record/capture.h"
#include "record/file_io.h"
#include "replay/dtrack_capture.h"
#include "replay/script_capture.h"
#include "tracksim/script.h"

using namespace imc::record;
using namespace imc::replay;

namespace {

struct Bundled {
  const char* name;
  double seconds;
};
constexpr Bundled kBundled[] = {
    {"blob_animal", 119},  {"landscape_paint", 62}, {"pipe_sketch", 62},
    {"mixed_session", 68}, {"undo_session", 83},    {"point_select", 62},
    {"scene_session", 90}, {"help_images", 60},     {"pipe_edit", 76}};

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

TEST_CASE("bundled captures: dtrack_pipes re-records from pipe_sketch through the DTrack path") {
  // captures/generate's dtrack_pipes: pipe_sketch.track as imc-tracksim --dtrack's
  // datagrams in the room of captures/dtrack_pipes.toml (z-up DTrack frame 1.65 m in
  // front, head body 1, Flystick 0, 60 Hz), 2 % duplicated and 2 % reordered.
  auto text = read_file(path_of("pipe_sketch", ".track"));
  REQUIRE(text.ok());
  auto script = imc::tracksim::TrackSimScript::parse(
      std::string(text.value().begin(), text.value().end()), "pipe_sketch");
  REQUIRE(script.ok());
  auto shipped_bytes = read_file(path_of("dtrack_pipes", ".capture"));
  REQUIRE(shipped_bytes.ok());
  const CaptureRead shipped = read_capture(shipped_bytes.value());
  REQUIRE(shipped.complete());
  CHECK(shipped.capture.info.tracking_rate_hz == 60);
  CHECK(shipped.capture.info.session_name == "dtrack_pipes");
  CHECK(shipped.capture.info.config_toml.find("protocol = \"dtrack\"") != std::string::npos);
  CHECK(shipped.capture.events.back().time_us >= 61900000);

  imc::tracksim::DtrackStreamOptions stream;
  stream.frame_rate_hz = 60;
  stream.mapping.rotation = {1, 0, 0, 0, 0, 1, 0, -1, 0};
  stream.mapping.translation_m = {0.0, 0.0, -1.65};
  stream.mapping.head_body = 1;
  stream.faults = {20000, 20000, 18};
  auto again = capture_from_script_dtrack(script.value(), shipped.capture.info, 62, stream);
  REQUIRE(again.ok());
  CHECK(again->capture.events == shipped.capture.events);
  // The faults happened and were handled by frame counter: dropped replies lost,
  // duplicates and held-back datagrams dropped, the head untracked now and then.
  CHECK(again->sent.dropped > 0);
  CHECK(again->received.duplicates == again->sent.duplicated);
  CHECK(again->received.late == again->sent.reordered);
  CHECK(again->received.lost == again->sent.dropped + again->sent.reordered);
  CHECK(again->received.head_untracked > 0);
  CHECK(again->received.frames == shipped.capture.events.size());
  for (std::size_t i = 1; i < shipped.capture.events.size(); ++i)
    CHECK(shipped.capture.events[i].time_us > shipped.capture.events[i - 1].time_us);
}
