// Saved meshes are named from the session's start (CaptureInfo::start_utc, capture
// version 2) plus the saving frame's capture time, by imc-master and by the replay
// alike, so a session that saves and then loads replays to the same LOAD_MESH.
#include <doctest/doctest.h>

#include <string>
#include <variant>

#include "master/master_replay.h"
#include "protocol/command.h"
#include "record/file_io.h"

using namespace imc::record;
using namespace imc::master;

namespace {

Capture mixed_session() {
  auto bytes = read_file(std::string(IMC_SOURCE_DIR) + "/captures/mixed_session.capture");
  REQUIRE(bytes.ok());
  CaptureRead r = read_capture(bytes.value());
  REQUIRE(r.complete());
  return r.capture;
}

std::vector<std::string> loaded_names(const MasterRun& run) {
  std::vector<std::string> names;
  for (const auto& e : run.log) {
    if (const auto* l = std::get_if<imc::protocol::LoadMesh>(&e.command)) names.push_back(l->name);
  }
  return names;
}

}  // namespace

TEST_CASE("save names: a session that saves then loads replays identically, named from its start") {
  Capture c = mixed_session();
  CHECK(c.info.start_utc.empty());  // a version-1 capture: the fixed replay start
  auto old = run_master(c);
  REQUIRE(old.ok());
  const auto old_names = loaded_names(old.value());
  REQUIRE(old_names.size() == 1);
  // "imc-20260101-HHMMSS-landscape.ply": the save's capture second on the replay start.
  const std::string& n = old_names[0];
  REQUIRE(n.size() == std::string("imc-20260101-000000-landscape.ply").size());
  CHECK(n.rfind("imc-20260101-00", 0) == 0);
  const int save_s = std::stoi(n.substr(15, 2)) * 60 + std::stoi(n.substr(17, 2));

  // Recorded as a live master records it: with its start, just before midnight.
  c.info.start_utc = "2026-12-31T23:59:59Z";
  const CaptureRead recorded = read_capture(encode_capture(c));
  REQUIRE(recorded.complete());
  REQUIRE(recorded.version == kCaptureVersion);  // the version with start_utc (2) or later
  REQUIRE(recorded.capture.info.start_utc == "2026-12-31T23:59:59Z");
  auto first = run_master(recorded.capture);
  auto second = run_master(recorded.capture);
  REQUIRE(first.ok());
  REQUIRE(second.ok());
  const auto names = loaded_names(first.value());
  REQUIRE(names.size() == 1);
  CHECK(names[0] == imc::master::save_file_name(civil_plus(*parse_utc("2026-12-31T23:59:59Z"),
                                                           std::uint64_t(save_s) * 1000000),
                                                "landscape"));
  CHECK(save_s >= 1);
  CHECK(names[0].rfind("imc-20270101-", 0) == 0);
  // The replay is reproducible: the same commands and hashes, run after run.
  REQUIRE(first.value().log.size() == second.value().log.size());
  for (std::size_t i = 0; i < first.value().log.size(); ++i) {
    CHECK(first.value().log[i].post_hash == second.value().log[i].post_hash);
    CHECK(first.value().log[i].command == second.value().log[i].command);
  }
  CHECK(first.value().final_hash == second.value().final_hash);
  // The name travels in the LOAD_MESH command (the replicas log and show it), not in
  // the Scene hash: another start gives another command, the same hashes.
  CHECK(first.value().log != old.value().log);
  CHECK(first.value().final_hash == old.value().final_hash);
}
