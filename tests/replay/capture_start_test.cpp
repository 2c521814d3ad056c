// A capture's start state is honoured by the replay: the quality parameter it recorded
// (INFO) is the master's, so the replay's SET_QUALITY and everything after follow it;
// the initial scene (SCEN) is the master's default start scene, which is what
// imc-master records (recording starts with the session), and any other one is refused
// by name instead of being replayed from the default scene.
#include <doctest/doctest.h>

#include <string>
#include <variant>

#include "master/master_replay.h"
#include "protocol/command.h"
#include "record/file_io.h"
#include "replay/harness.h"
#include "replay/script_capture.h"
#include "tracksim/script.h"

using namespace imc::record;
using namespace imc::replay;
using imc::master::MasterReplay;
using imc::master::run_master;

namespace {

Capture blob_session(float quality) {
  auto text = read_file(std::string(IMC_SOURCE_DIR) + "/captures/blob_animal.track");
  REQUIRE(text.ok());
  auto script = imc::tracksim::TrackSimScript::parse(
      std::string(text.value().begin(), text.value().end()), "blob_animal.track");
  REQUIRE(script.ok());
  CaptureInfo info;
  info.quality_edge_length_m = quality;
  auto c = capture_from_script(script.value(), info, 15.0);
  REQUIRE(c.ok());
  return c.value();
}

}  // namespace

TEST_CASE("capture start: the recorded quality is the replay's, on all nine instances") {
  const Capture fine = blob_session(0.03f);
  const Capture coarse = blob_session(0.04f);
  auto a = run_master(fine);
  auto b = run_master(coarse);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE_FALSE(a.value().log.empty());
  const auto* q = std::get_if<imc::protocol::SetQuality>(&a.value().log.front().command);
  REQUIRE(q != nullptr);
  CHECK(q->edge_length_m == 0.03f);
  CHECK(a.value().final_hash != b.value().final_hash);  // the quality shaped the session
  HarnessOptions h;
  h.replicas = 8;
  auto nine = run_harness(fine, h);
  REQUIRE(nine.ok());
  CHECK(nine.value().identical());
  CHECK(nine.value().master_hash == a.value().final_hash);
}

TEST_CASE("capture start: a scene other than the default start scene is refused, not replaced") {
  Capture c = blob_session(0.04f);
  c.initial_scene = {1, 2, 3, 4};
  auto r = run_master(c);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() ==
        "capture: initial scene: expected the default start scene (empty), got 4 bytes");
}
