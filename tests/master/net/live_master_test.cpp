// What imc-master builds around the running master (master/net/live_master.h,
// client_table.h): the --json counters object, the capture header of a session, the
// hooks that record it, and the client table's one state per replica for the GUI.
#include <doctest/doctest.h>

#include <filesystem>

#include "master/net/client_table.h"
#include "master/net/live_master.h"
#include "record/capture.h"
#include "record/file_io.h"
#include "replica/scene.h"

using namespace imc;

TEST_CASE("live master: the --json object names every counter in a fixed order") {
  master::net::LiveMasterResult r;
  r.seq = 12;
  r.hash = 0xab;
  r.commands = 13;
  r.input_frames = 300;
  r.tracking.replies = 290;
  r.tracking.timeouts = 10;
  r.tracking.malformed = 1;
  r.tracking.connections = 2;
  r.broadcast.commands_sent = 13;
  r.broadcast.snapshots_sent = 1;
  r.broadcast.divergence_reports = 3;
  r.broadcast.rejected_handshakes = 4;
  r.broadcast.protocol_violations = 5;
  r.broadcast.dropped_stuck = 6;
  r.broadcast.admitted = 8;
  r.sync_sent = 99;
  r.stop_reason = "--exit-after";
  r.clients = {"client 1 127.0.0.1:5 online", "client \"2\""};
  CHECK(master::net::result_json(r) ==
        "{\"seq\":12,\"hash\":\"0x00000000000000ab\",\"commands\":13,\"input_frames\":300,"
        "\"tracking_replies\":290,\"tracking_timeouts\":10,\"tracking_malformed\":1,"
        "\"tracking_connections\":2,\"commands_sent\":13,\"snapshots_sent\":1,"
        "\"divergence_reports\":3,\"rejected_handshakes\":4,\"refused_keys\":0,\"protocol_"
        "violations\":5,"
        "\"dropped_stuck\":6,\"admitted\":8,\"sync_sent\":99,\"stop_reason\":\"--exit-after\","
        "\"clients\":[\"client 1 127.0.0.1:5 online\",\"client \\\"2\\\"\"]}\n");
  CHECK(master::net::result_json({}).find("\"stop_reason\":\"\",\"clients\":[]}\n") !=
        std::string::npos);
}

TEST_CASE("live master: with DTrack input the --json object adds its counters before stop_reason") {
  master::net::LiveMasterResult r;
  r.dtrack_input = true;
  r.dtrack.input.datagrams = 970;
  r.dtrack.input.frames = 937;
  r.dtrack.input.lost = 33;
  r.dtrack.input.late = 25;
  r.dtrack.input.duplicates = 8;
  r.dtrack.input.malformed_lines = 1;
  r.dtrack.input.refused = 2;
  r.dtrack.input.no_frame_counter = 3;
  r.dtrack.input.restarts = 4;
  r.dtrack.input.head_untracked = 5;
  r.dtrack.input.wand_untracked = 6;
  r.dtrack.input.bad_rotation = 7;
  r.dtrack.before_start = 9;
  CHECK(master::net::result_json(r).find(
            "\"sync_sent\":0,\"dtrack_datagrams\":970,\"dtrack_frames\":937,\"dtrack_lost\":33,"
            "\"dtrack_late\":25,\"dtrack_duplicates\":8,\"dtrack_malformed_lines\":1,"
            "\"dtrack_refused\":2,\"dtrack_no_frame_counter\":3,\"dtrack_restarts\":4,"
            "\"dtrack_head_untracked\":5,\"dtrack_wand_untracked\":6,\"dtrack_bad_rotation\":7,"
            "\"dtrack_before_start\":9,\"stop_reason\":\"\"") != std::string::npos);
  CHECK(master::net::result_json({}).find("dtrack") == std::string::npos);
}

TEST_CASE("live master: the capture header of a DTrack session names its socket") {
  master::net::LiveMasterOptions o;
  o.rate_hz = 100.0;
  o.dtrack.emplace();
  o.dtrack->address = "239.0.0.1";
  o.dtrack->port = 5000;
  const record::CaptureInfo info = master::net::session_capture_info(o, "");
  CHECK(info.session_name == "imc-master 239.0.0.1:5000");
  CHECK(info.source == "imc-master --dtrack 239.0.0.1:5000");
  CHECK(info.tracking_rate_hz == 100);
}

TEST_CASE("live master: the capture header names the tracking server and the session") {
  master::net::LiveMasterOptions o;
  o.tracking_host = "10.0.0.5";
  o.tracking_port = 7700;
  o.rate_hz = 60.0;
  o.core.quality_edge_length_m = 0.03f;
  o.core.await_button = true;
  o.session_start = record::CivilTime{2026, 3, 4, 5, 6, 7};
  const record::CaptureInfo info = master::net::session_capture_info(o, "[room]\n");
  CHECK(info.session_name == "imc-master 10.0.0.5:7700");
  CHECK(info.source == "imc-master --tracking 10.0.0.5:7700");
  CHECK(info.config_toml == "[room]\n");
  CHECK(info.quality_edge_length_m == 0.03f);
  CHECK(info.tracking_rate_hz == 60);
  CHECK(info.start_utc == "2026-03-04T05:06:07Z");
  CHECK(info.await_button);
}

TEST_CASE("live master: the recording hooks stream the session into its files") {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "live_master";
  std::filesystem::create_directories(dir);
  const std::string capture = (dir / "hooks.capture").string();
  record::SessionFiles files;
  const replica::Scene start;
  REQUIRE(files.open(capture, "", record::CaptureInfo{}, start.hash(), start.to_bytes()).ok());
  master::net::LiveMasterHooks hooks;
  master::net::record_session(files, hooks);
  REQUIRE(hooks.on_input);
  REQUIRE(hooks.on_operator);
  REQUIRE(hooks.on_command);
  CHECK_FALSE(hooks.on_frame);
  hooks.on_input(0, false, "27 Target glasses [0,1,0][1,0,0,0]\n");
  hooks.on_input(20000, true, "");
  record::InputEvent tool;
  tool.time_us = 20000;
  tool.kind = record::EventKind::operator_tool;
  tool.tool = 3;
  hooks.on_operator(tool);
  REQUIRE(files.finish().ok());
  auto bytes = record::read_file(capture);
  REQUIRE(bytes.ok());
  const record::CaptureRead read = record::read_capture(bytes.value());
  REQUIRE(read.complete());
  REQUIRE(read.capture.events.size() == 3);
  CHECK(read.capture.events[0].reply == "27 Target glasses [0,1,0][1,0,0,0]\n");
  CHECK(read.capture.events[1].kind == record::EventKind::tracking_timeout);
  CHECK(read.capture.events[2] == tool);
}

TEST_CASE("client table: one state per replica, rejoined connections' old entries left out") {
  using master::net::ClientState;
  master::net::ClientTable t;
  t.add(1, "a").state = ClientState::online;
  t.add(2, "b").state = ClientState::offline;  // replica 2's first connection
  t.add(3, "c").state = ClientState::diverged;
  t.add(4, "b").state = ClientState::inactive;  // replica 2 again, before WELCOME
  CHECK(t.replica_states(3) == std::vector<ClientState>{ClientState::online, ClientState::diverged,
                                                        ClientState::inactive});
  CHECK(t.replica_states(8).size() == 4);  // fewer connections than replicas: all shown
  t.find(1)->state = ClientState::offline;
  CHECK(
      t.replica_states(1) ==
      std::vector<ClientState>{ClientState::diverged, ClientState::inactive});  // none left to drop
}
