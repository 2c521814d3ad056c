// imc-replay's subcommands as library functions (replay/file_commands.h,
// replay/proof_commands.h) on the bundled captures: the exact reports they print, the
// hash file verify reads and writes, the exit status of each failure.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "record/file_io.h"
#include "replay/file_commands.h"
#include "replay/proof_commands.h"

using namespace imc::replay;

namespace {

const std::string kCaptures = std::string(IMC_SOURCE_DIR) + "/captures/";

struct Printed {
  int status = 0;
  std::string out;
};

// Runs a subcommand with its report going to a temporary file, and reads it back.
Printed printed(const std::function<int(std::FILE*)>& command) {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  Printed p;
  p.status = command(f);
  std::fflush(f);
  std::rewind(f);
  char buf[4096];
  for (std::size_t n = 0; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) p.out.append(buf, n);
  std::fclose(f);
  return p;
}

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "replay_commands";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first `bytes` bytes of a bundled capture: a cut-short file.
std::string cut_capture(std::size_t bytes) {
  auto whole = imc::record::read_file(kCaptures + "pipe_sketch.capture");
  REQUIRE(whole.ok());
  whole.value().resize(bytes);
  const std::string path = scratch("cut.capture");
  REQUIRE(imc::record::write_file(path, whole.value()).ok());
  return path;
}

}  // namespace

TEST_CASE("replay commands: info describes a capture in text and JSON") {
  const std::string path = kCaptures + "pipe_sketch.capture";
  const Printed text = printed([&](std::FILE* out) { return info(path, false, out); });
  CHECK(text.status == kExitOk);
  CHECK(text.out == "capture " + path +
                        ": session 'pipe_sketch' (imc-replay record-script pipe_sketch.track), "
                        "61.98 s at 50 Hz: 3092 replies, 8 timeouts, 0 joystick events, 0 "
                        "operator events, initial scene 0 bytes, quality 0.04 m, version 1, "
                        "started (no start time)\n");
  const Printed json = printed([&](std::FILE* out) { return info(path, true, out); });
  CHECK(json.out ==
        "{\"kind\":\"capture\",\"session\":\"pipe_sketch\",\"events\":3100,\"replies\":3092,"
        "\"timeouts\":8,\"joystick\":0,\"operator\":0,\"await_button\":false,\"seconds\":61.980,"
        "\"rate_hz\":50,\"version\":1,\"start_utc\":\"\",\"intact\":true}\n");
  const Printed cut = printed([&](std::FILE* out) { return info(cut_capture(3000), true, out); });
  CHECK(cut.status == kExitDamaged);
  CHECK(cut.out.find("\"intact\":false}") != std::string::npos);
  CHECK(printed([](std::FILE* out) { return info("/nonexistent/x.capture", false, out); }).status ==
        kExitUsage);
}

TEST_CASE("replay commands: verify checks a bundled capture against its hash file") {
  VerifyOptions v;
  v.capture_path = kCaptures + "pipe_sketch.capture";
  const Printed ok = printed([&](std::FILE* out) { return verify(v, out); });
  CHECK(ok.status == kExitOk);
  CHECK(ok.out == v.capture_path + ": ok input events=3100 hash=0x9caf53e5b54e0ad3\n" +
                      v.capture_path + ": ok final seq=783 hash=0x23d1ed4e21c713d7\n" +
                      v.capture_path + ": ok scene seq=783 hash=0xfd82e23bf8cad370\n");
  CHECK(hash_path_of(v.capture_path) == kCaptures + "pipe_sketch.hash");
  CHECK(hash_path_of("x.cap") == "x.cap.hash");

  v.hash_path = scratch("wrong.hash");
  std::ofstream(v.hash_path) << "# a comment\ninput events=3100 hash=0x0000000000000001\n";
  const Printed wrong = printed([&](std::FILE* out) { return verify(v, out); });
  CHECK(wrong.status == kExitMismatch);
  CHECK(wrong.out == v.capture_path + ": MISMATCH: " + v.hash_path +
                         ":2 expects 'input events=3100 hash=0x0000000000000001', replay gives "
                         "'input events=3100 hash=0x9caf53e5b54e0ad3'\n");
  std::ofstream(v.hash_path) << "# nothing\n";
  CHECK(printed([&](std::FILE* out) { return verify(v, out); }).out ==
        v.capture_path + ": " + v.hash_path + " holds no hash to check\n");
  std::ofstream(v.hash_path) << "speed 12\n";
  CHECK(printed([&](std::FILE* out) { return verify(v, out); }).out ==
        v.capture_path + ": " + v.hash_path + ":1: 'speed 12' cannot be checked by this build\n");
}

TEST_CASE("replay commands: verify --write writes the hash file verify then accepts") {
  const std::string capture = scratch("copy.capture");
  std::filesystem::copy_file(kCaptures + "pipe_sketch.capture", capture,
                             std::filesystem::copy_options::overwrite_existing);
  VerifyOptions w;
  w.capture_path = capture;
  w.write = true;
  w.input_only = true;
  const Printed wrote = printed([&](std::FILE* out) { return verify(w, out); });
  CHECK(wrote.status == kExitOk);
  CHECK(wrote.out == "wrote " + scratch("copy.hash") + "\n");
  CHECK(file_text(scratch("copy.hash")) ==
        "# Expected hashes of copy.capture (imc-replay verify).\n"
        "input events=3100 hash=0x9caf53e5b54e0ad3\n");
  VerifyOptions v;
  v.capture_path = capture;
  CHECK(printed([&](std::FILE* out) { return verify(v, out); }).status == kExitOk);
  // A damaged capture is not verified.
  v.capture_path = cut_capture(3000);
  CHECK(printed([&](std::FILE* out) { return verify(v, out); }).status == kExitDamaged);
}

TEST_CASE("replay commands: chain prints the master's log and ends with the final line") {
  ChainOptions c;
  c.path = kCaptures + "pipe_sketch.capture";
  const Printed master = printed([&](std::FILE* out) { return chain(c, out); });
  CHECK(master.status == kExitOk);
  CHECK(master.out.rfind("seq 1 ", 0) == 0);
  CHECK(master.out.find("\nfinal seq=783 hash=0x23d1ed4e21c713d7\n") == master.out.size() - 39);
  c.input = true;
  const Printed input = printed([&](std::FILE* out) { return chain(c, out); });
  CHECK(input.out.rfind("event 0 t=0 0x", 0) == 0);
  CHECK(input.out.find("\ninput events=3100 hash=0x9caf53e5b54e0ad3\n") != std::string::npos);
}

TEST_CASE("replay commands: run proves a slice identical on every replica") {
  RunOptions r;
  r.capture_path = kCaptures + "pipe_sketch.capture";
  r.replicas = 2;
  r.seconds = 2.0;
  const Printed text = printed([&](std::FILE* out) { return run(r, out); });
  CHECK(text.status == kExitOk);
  CHECK(text.out == "capture " + r.capture_path +
                        ": 100 events, 7 commands, 14 hash comparisons\n"
                        "  master     seq=7 hash=0xc195d7bbe1fd84e8\n"
                        "  replica 0  seq=7 hash=0xc195d7bbe1fd84e8\n"
                        "  replica 1  seq=7 hash=0xc195d7bbe1fd84e8\n"
                        "identical: yes (3/3 instances)\n");
  r.json = true;
  const Printed json = printed([&](std::FILE* out) { return run(r, out); });
  CHECK(json.out == "{\"capture\":\"" + r.capture_path +
                        "\",\"events\":100,\"commands\":7,\"comparisons\":14,\"master\":{\"seq\":7,"
                        "\"hash\":\"0xc195d7bbe1fd84e8\"},\"replicas\":[{\"seq\":7,\"hash\":"
                        "\"0xc195d7bbe1fd84e8\"},{\"seq\":7,\"hash\":\"0xc195d7bbe1fd84e8\"}],"
                        "\"identical\":true}\n");
}

TEST_CASE("replay commands: a run report names the first divergence and its differences") {
  HarnessReport r;
  r.events = 10;
  r.commands = 3;
  r.comparisons = 6;
  r.master_seq = 3;
  r.master_hash = 0xab;
  r.replica_seq = {3, 2};
  r.replica_hash = {0xab, 0xcd};
  r.divergence = Divergence{1, 2, "ACTION", 0x11, 0x22, {"vertex 4 position", "free list"}};
  CHECK(run_report_text(r, "x.capture") ==
        "capture x.capture: 10 events, 3 commands, 6 hash comparisons\n"
        "  master     seq=3 hash=0x00000000000000ab\n"
        "  replica 0  seq=3 hash=0x00000000000000ab\n"
        "  replica 1  seq=2 hash=0x00000000000000cd  DIFFERS\n"
        "identical: no (2/3 instances)\n"
        "first divergence: replica 1 at seq 2 (ACTION): expected 0x0000000000000011 found "
        "0x0000000000000022\n"
        "  vertex 4 position\n"
        "  free list\n");
  CHECK(run_report_json(r, "x\"y.capture") ==
        "{\"capture\":\"x\\\"y.capture\",\"events\":10,\"commands\":3,\"comparisons\":6,"
        "\"master\":{\"seq\":3,\"hash\":\"0x00000000000000ab\"},\"replicas\":[{\"seq\":3,"
        "\"hash\":\"0x00000000000000ab\"},{\"seq\":2,\"hash\":\"0x00000000000000cd\"}],"
        "\"identical\":false,\"divergence\":{\"replica\":1,\"seq\":2,\"command\":\"ACTION\","
        "\"differences\":[\"vertex 4 position\",\"free list\"]}}\n");
}

TEST_CASE("replay commands: fuzz adds up its seeds and names the first failing one") {
  FuzzOptions o;
  o.capture_path = "x.capture";
  o.replicas = 2;
  FuzzSummary s;
  HarnessReport good;
  good.master_hash = 1;
  good.replica_seq = {0, 0};
  good.replica_hash = {1, 1};
  good.comparisons = 5;
  HarnessReport missed = good;
  missed.injections.resize(2);
  missed.detections = 1;
  missed.misses = 1;
  CHECK_FALSE(s.add(4, good));
  CHECK(s.add(5, missed));
  CHECK(s.add(6, missed));
  CHECK(fuzz_report_text(s, o) ==
        "fuzz x.capture: 3 seeds, 4 injections, 2 detected at the first command after them, 0 "
        "resyncs, 2 misses, 0 false alarms, 2 seeds not ending 3/3 identical\n"
        "first failing seed: 5\n");
  CHECK(fuzz_report_json(s, o) ==
        "{\"capture\":\"x.capture\",\"seeds\":3,\"injections\":4,\"detections\":2,\"resyncs\":0,"
        "\"misses\":2,\"false_alarms\":0,\"failed_seeds\":2,\"comparisons\":15}\n");

  o.capture_path = kCaptures + "pipe_sketch.capture";
  o.seeds = 2;
  o.min_injections = 1;  // none are injected without --inject
  const Printed none = printed([&](std::FILE* out) { return fuzz(o, out); });
  CHECK(none.status == kExitMismatch);
  CHECK(none.out.find(": 2 seeds, 0 injections,") != std::string::npos);
}

TEST_CASE("replay commands: record-script writes a capture of the script's replies") {
  RecordOptions r;
  r.script_path = kCaptures + "pipe_sketch.track";
  r.out_path = scratch("recorded.capture");
  r.seconds = 2.0;
  r.info.tracking_rate_hz = 50;
  r.info.quality_edge_length_m = 0.04f;
  const Printed p = printed([&](std::FILE* out) { return record_script(r, out); });
  CHECK(p.status == kExitOk);
  CHECK(p.out.rfind(r.out_path + ": 100 events, 2.0 s, ", 0) == 0);
  const Printed described = printed([&](std::FILE* out) { return info(r.out_path, false, out); });
  CHECK(described.out.find("session 'pipe_sketch.track' (imc-replay record-script "
                           "pipe_sketch.track), 1.98 s at 50 Hz: 99 replies, 1 timeouts") !=
        std::string::npos);
  r.script_path = "/nonexistent/x.track";
  CHECK(printed([&](std::FILE* out) { return record_script(r, out); }).status == kExitUsage);
}
