// The in-process nine-instance harness: every replica applies every command and matches
// the master's hash after each; jitter never changes the result; each injected fault
// is rejected at the first command after it and healed by a snapshot.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "master/master_replay.h"
#include "record/file_io.h"
#include "replay/harness.h"
#include "replay/scene_diff.h"
#include "replay/script_capture.h"
#include "replica/corruption.h"
#include "tracksim/script.h"

using namespace imc::record;
using namespace imc::replay;
using imc::master::MasterReplay;
using imc::master::run_master;

namespace {

// The first 30 s of the bundled pipe sketch (tool pick, strokes, extensions).
const Capture& session() {
  static const Capture capture = [] {
    auto text = read_file(std::string(IMC_SOURCE_DIR) + "/captures/pipe_sketch.track");
    REQUIRE(text.ok());
    auto script = imc::tracksim::TrackSimScript::parse(
        std::string(text.value().begin(), text.value().end()), "pipe_sketch.track");
    REQUIRE(script.ok());
    auto c = capture_from_script(script.value(), CaptureInfo{}, 30.0);
    REQUIRE(c.ok());
    return c.value();
  }();
  return capture;
}

}  // namespace

TEST_CASE("harness: nine instances apply every command and end identical") {
  HarnessOptions o;
  o.replicas = 8;
  o.jitter_seed = 1;
  auto r = run_harness(session(), o);
  REQUIRE(r.ok());
  const HarnessReport& report = r.value();
  CHECK(report.identical());
  CHECK(report.commands > 100);
  CHECK(report.comparisons == 8 * report.commands);  // each replica checked each command once
  CHECK(report.false_alarms == 0);
  CHECK(report.resyncs == 0);
  CHECK_FALSE(report.divergence.has_value());
  CHECK(report.master_seq == report.commands);
}

TEST_CASE("harness: the jitter seed changes the schedule, never the result") {
  std::set<std::uint64_t> finals;
  for (std::uint64_t seed : {2, 3, 4}) {
    HarnessOptions o;
    o.replicas = 3;
    o.jitter_seed = seed;
    o.min_interval_ms = seed == 4 ? 100 : 5;  // one run with the slowest frames only
    auto r = run_harness(session(), o);
    REQUIRE(r.ok());
    CHECK(r.value().identical());
    finals.insert(r.value().master_hash);
  }
  CHECK(finals.size() == 1);
}

TEST_CASE("harness: every injection is rejected at the next command and resynced") {
  std::set<std::string> kinds;
  std::uint64_t injections = 0;
  for (std::uint64_t seed : {11, 12, 13}) {
    HarnessOptions o;
    o.replicas = 8;
    o.jitter_seed = seed;
    o.inject_ppm = 3000;
    auto r = run_harness(session(), o);
    REQUIRE(r.ok());
    const HarnessReport& report = r.value();
    if (report.misses || report.false_alarms) {
      for (const std::string& n : report.notes) MESSAGE(n);
    }
    CHECK(report.identical());
    CHECK(report.misses == 0);
    CHECK(report.false_alarms == 0);
    CHECK(report.detections == report.injections.size());
    CHECK(report.resyncs >= report.detections);
    for (const Injection& i : report.injections) {
      CHECK(i.rejected_seq == i.expect_seq);
      CHECK(i.resynced);
      kinds.insert(i.what);
    }
    injections += report.injections.size();
  }
  CHECK(injections >= 20);
  CHECK(kinds.count("drop") == 1);
  CHECK(kinds.count("duplicate") == 1);
  CHECK(kinds.count("reorder") == 1);
  CHECK(kinds.size() >= 6);
}

TEST_CASE("harness: the same options give the same report") {
  HarnessOptions o;
  o.replicas = 4;
  o.jitter_seed = 99;
  o.inject_ppm = 3000;
  auto a = run_harness(session(), o);
  auto b = run_harness(session(), o);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a.value().notes == b.value().notes);
  CHECK(a.value().injections.size() == b.value().injections.size());
  CHECK(a.value().comparisons == b.value().comparisons);
  CHECK(a.value().replica_hash == b.value().replica_hash);
}

TEST_CASE("harness: refuses a capture with a non-default initial scene and bad intervals") {
  Capture c = session();
  c.initial_scene = {1, 2, 3};
  CHECK(run_harness(c, {}).error().message() ==
        "capture: initial scene: expected the default start scene (empty), got 3 bytes");
  HarnessOptions o;
  o.min_interval_ms = 0;
  CHECK(run_harness(session(), o).error().message() ==
        "harness options: frame interval: expected 0 < min <= max, got 0..100");
}

TEST_CASE("master replay: the same capture gives the same hash-chained log") {
  auto a = run_master(session());
  auto b = run_master(session());
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a.value().log == b.value().log);
  imc::record::CommandLog log;
  log.initial_hash = imc::replica::Scene().hash();
  log.entries = a.value().log;
  CHECK(imc::record::check_chain(log).ok());
  CHECK(a.value().final_hash == a.value().log.back().post_hash);
}

TEST_CASE("scene diff: names the corrupted vertex") {
  MasterReplay m(CaptureInfo{});
  (void)m.start();
  imc::replica::Scene a;
  for (const auto& e : m.core().log().entries) REQUIRE(a.apply(e.command).ok());
  imc::replica::Scene b = a;
  CHECK(scene_differences(a, b).empty());
  REQUIRE(imc::replica::corrupt(b, imc::replica::CorruptionKind::vertex, 5).ok());
  const auto d = scene_differences(a, b);
  REQUIRE_FALSE(d.empty());
  CHECK(d[0].rfind("vertex ", 0) == 0);
  CHECK(d[0].find(" position: expected (") != std::string::npos);
  imc::replica::Scene c = a;
  REQUIRE(imc::replica::corrupt(c, imc::replica::CorruptionKind::radius, 1).ok());
  const auto e = scene_differences(a, c);
  REQUIRE(e.size() == 1);
  CHECK(e[0].rfind("canonical bytes (docs/scene_format.md) first differ at offset ", 0) == 0);
}

TEST_CASE("master replay: a save comes back as a load slot named from the capture time") {
  auto bytes = read_file(std::string(IMC_SOURCE_DIR) + "/captures/mixed_session.capture");
  REQUIRE(bytes.ok());
  const CaptureRead read = read_capture(bytes.value());
  REQUIRE(read.complete());
  auto run = run_master(read.capture);
  REQUIRE(run.ok());
  std::size_t loads = 0;
  for (const auto& e : run.value().log) {
    if (const auto* load = std::get_if<imc::protocol::LoadMesh>(&e.command)) {
      ++loads;
      CHECK(load->name.rfind("imc-20260101-0000", 0) == 0);
      CHECK(load->name.find("-landscape.ply") != std::string::npos);
      CHECK_FALSE(load->bytes.empty());
    }
  }
  CHECK(loads == 1);
}
