// run --processes without the programs: the lines it reads from them, the command
// lines it gives them, and the verdict it prints (replay/processes/program_lines.h,
// session_plan.h, session_report.h).
#include <doctest/doctest.h>

#include "protocol/command.h"
#include "replay/processes/program_lines.h"
#include "replay/processes/session_plan.h"
#include "replay/processes/session_report.h"

namespace imc::replay::processes {

TEST_CASE("processes: the listening port and the final line as the programs print them") {
  CHECK_FALSE(listening_port("imc-master: listening on 127.0.0.1:5"));  // no newline yet
  CHECK(listening_port("x\nimc-master: listening on 127.0.0.1:38021\n") == 38021);
  CHECK(listening_port("imc-tracksim: listening on [::1]:7700\nmore\n") == 7700);
  CHECK_FALSE(listening_port("listening on 127.0.0.1:0\n"));
  CHECK_FALSE(listening_port("listening on nowhere\n"));
  CHECK(final_line("log\nfinal seq=783 hash=0xb34858e1fbf6c21b\n") ==
        FinalLine{783, 0xb34858e1fbf6c21bULL});
  CHECK(final_line("final seq=0 hash=0x0000000000000001") == FinalLine{0, 1});
  CHECK_FALSE(final_line("the final seq=3 hash=0x1\n"));  // not at a line's start
  CHECK_FALSE(final_line("final seq=3\n"));
  CHECK_FALSE(final_line(""));
}

TEST_CASE("processes: --replica-arg items name a replica below --replicas") {
  auto ok = parse_replica_args({"3:--protocol-version=2", "0:--stall-at=0.5"}, 8);
  REQUIRE(ok);
  CHECK(*ok == ReplicaArgs{{3, "--protocol-version=2"}, {0, "--stall-at=0.5"}});
  CHECK(parse_replica_args({"8:--x"}, 8).error().message() ==
        "--replica-arg '8:--x': expected I:ARG with I below --replicas 8");
  CHECK(parse_replica_args({"x:--y"}, 8).error().message() ==
        "--replica-arg 'x:--y': expected I:ARG with I below --replicas 8");
  CHECK(parse_replica_args({"--y"}, 2).error().message() ==
        "--replica-arg '--y': expected I:ARG with I below --replicas 2");
}

TEST_CASE("processes: the command lines of the tracking server, the master and a replica") {
  SessionPlan p;
  p.bin_dir = "/b";
  p.capture_file = "/w/session.capture";
  p.command_log = "/w/master.clog";
  p.replicas = 2;
  p.rate_hz = 50;
  p.session_start = "2026-01-01T00:00:00Z";
  p.config = {"--config", "/w/room.toml"};
  p.replica_args = {{1, "--extra"}};
  CHECK(tracksim_argv(p) == std::vector<std::string>{"/b/imc-tracksim", "--config", "/w/room.toml",
                                                     "--bind", "127.0.0.1", "--port", "0",
                                                     "--capture", "/w/session.capture"});
  CHECK(master_argv(p, 7700) == std::vector<std::string>{"/b/imc-master",
                                                         "--config",
                                                         "/w/room.toml",
                                                         "--headless",
                                                         "--lockstep",
                                                         "--wait-replicas",
                                                         "2",
                                                         "--tracking",
                                                         "127.0.0.1:7700",
                                                         "--listen",
                                                         "127.0.0.1:0",
                                                         "--no-sync",
                                                         "--rate",
                                                         "50",
                                                         "--session-start",
                                                         "2026-01-01T00:00:00Z",
                                                         "--stall-timeout-ms",
                                                         "600000",
                                                         "--command-log",
                                                         "/w/master.clog",
                                                         "--session-dir",
                                                         "/w/master.clog.sessions",
                                                         "--replica-queue-limit",
                                                         "2147483648",
                                                         "--operator-events",
                                                         "/w/session.capture"});
  // Without room screens: the DAVE's four, two eyes each.
  CHECK(replica_argv(p, 0, 7000) == std::vector<std::string>{"/b/imc-replica", "--config",
                                                             "/w/room.toml", "--headless",
                                                             "--master", "127.0.0.1:7000",
                                                             "--screen", "front", "--eye", "left"});
  CHECK(replica_argv(p, 1, 7000).back() == "--extra");
  CHECK(replica_argv(p, 7, 7000)[7] == "floor");
  p.screens = {"wall"};
  CHECK(replica_argv(p, 5, 7000)[7] == "wall");
  CHECK(replica_argv(p, 5, 7000)[9] == "right");
}

namespace {

std::vector<record::LogEntry> log_of(std::initializer_list<std::uint64_t> posts) {
  std::vector<record::LogEntry> out;
  std::uint64_t seq = 0, pre = 1;
  for (std::uint64_t post : posts) {
    out.push_back({protocol::Reset{++seq, pre}, post});
    pre = post;
  }
  return out;
}

SessionResult result_of(std::uint32_t replicas) {
  SessionResult r;
  r.capture_path = "a.capture";
  r.events = 100;
  r.commands = 7;
  r.replicas = replicas;
  r.wall_s = 1.5;
  r.reference = {7, 0xab};
  r.instances.push_back({"imc-master", 0, "exited with status 0", FinalLine{7, 0xab}});
  for (std::uint32_t i = 0; i < replicas; ++i) {
    r.instances.push_back(
        {"replica" + std::to_string(i), 0, "exited with status 0", FinalLine{7, 0xab}});
  }
  r.log = {true, "identical (7 commands)"};
  return r;
}

}  // namespace

TEST_CASE("processes: the master's command log against the in-process log") {
  const auto want = log_of({2, 3, 4});
  record::CommandLogRead got;
  got.log.entries = want;
  CHECK(compare_logs(want, got).same);
  CHECK(compare_logs(want, got).text == "identical (3 commands)");
  got.log.entries[1].post_hash = 9;
  CHECK(compare_logs(want, got).text ==
        "differs first at seq 2 (RESET in-process, RESET from imc-master)");
  got.log.entries.pop_back();
  got.log.entries.pop_back();
  CHECK(compare_logs(want, got).text == "imc-master logged 1 commands, the in-process replay 3");
  got.error = base::Error{base::ErrorKind::truncated_header,
                          "command log chunk 2",
                          base::at_offset(9),
                          "chunk header",
                          "24",
                          "0"};
  CHECK(compare_logs(want, got).text ==
        "the master's command log: command log chunk 2 at offset 9: truncated header: need 24 "
        "bytes for chunk header, 0 left");
}

TEST_CASE("processes: the verdict in text and JSON") {
  SessionResult ok = result_of(1);
  CHECK(ok.identical());
  CHECK(session_report_text(ok) ==
        "capture a.capture: 100 events, 7 commands, through imc-tracksim, imc-master and 1 "
        "imc-replica processes over loopback in 1.50 s\n"
        "  in-process seq=7 hash=0x00000000000000ab\n"
        "  master     seq=7 hash=0x00000000000000ab\n"
        "  replica 0  seq=7 hash=0x00000000000000ab\n"
        "  master's command log vs in-process: identical (7 commands)\n"
        "identical: yes (2/2 instances)\n");
  CHECK(session_report_json(ok) ==
        "{\"capture\":\"a.capture\",\"mode\":\"processes\",\"events\":100,\"commands\":7,"
        "\"wall_s\":1.500,\"in_process\":{\"seq\":7,\"hash\":\"0x00000000000000ab\"},"
        "\"instances\":[{\"name\":\"imc-master\",\"exit\":0,\"seq\":7,\"hash\":"
        "\"0x00000000000000ab\"},{\"name\":\"replica0\",\"exit\":0,\"seq\":7,\"hash\":"
        "\"0x00000000000000ab\"}],\"command_log\":\"identical (7 commands)\",\"identical\":true,"
        "\"failure\":\"\"}\n");

  SessionResult bad = result_of(2);
  bad.reference_given = true;
  bad.instances[2].final = FinalLine{6, 0xcd};
  bad.instances[1].final.reset();
  bad.instances[1].exit_text = "was killed by signal 15";
  bad.log = {};
  bad.failure = "timed out after 12 s; still running: replica0";
  CHECK_FALSE(bad.identical());
  CHECK(session_report_text(bad) ==
        "capture a.capture: 100 events, 7 commands, through imc-tracksim, imc-master and 2 "
        "imc-replica processes over loopback in 1.50 s\n"
        "  in-process seq=7 hash=0x00000000000000ab  (given by --expect-hash)\n"
        "  master     seq=7 hash=0x00000000000000ab\n"
        "  replica 0  no final line (was killed by signal 15)\n"
        "  replica 1  seq=6 hash=0x00000000000000cd  DIFFERS\n"
        "identical: no (1/3 instances)\n"
        "failure: timed out after 12 s; still running: replica0\n");

  SessionResult log_differs = result_of(1);
  log_differs.log = {false, "imc-master logged 6 commands, the in-process replay 7"};
  CHECK(session_report_text(log_differs)
            .find("identical: no (2/2 instances; the master's command log differs)\n") !=
        std::string::npos);
}

}  // namespace imc::replay::processes
