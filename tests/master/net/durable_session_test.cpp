// Durable sessions (master/net/durable_session.h): a session folder written through
// DurableSession's hooks as LiveMaster calls them, resumed by resume_session(); the
// keyframe fallback, a finished session, rotation, WalFile truncation.
#include <doctest/doctest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "master/master_core.h"
#include "master/net/durable_session.h"
#include "record/file_io.h"
#include "record/keyframe_file.h"

using namespace imc;
using namespace imc::master::net;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  TempDir() {
    char tmpl[] = "/tmp/imc-durable-test.XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string path;
};

// A master that makes its start commands and `n` cursor radius changes, each batch
// through the hooks as LiveMaster::send_all runs them.
struct Run {
  master::MasterCore core;
  LiveMasterHooks hooks;
  void batch(const std::vector<protocol::Command>& commands) {
    for (const auto& c : commands)
      hooks.on_command(c, core.log().entries[protocol::sequence_number(c) - 1].post_hash);
    hooks.before_send();
    hooks.after_send(core);
  }
  void radius_changes(int n) {
    for (int i = 0; i < n; ++i) {
      auto c = core.submit(protocol::SetCursorRadius{.radius_m = 0.1f + 0.01f * (i % 7)});
      REQUIRE(c.ok());
      batch({c.value()});
    }
  }
};

SessionOptions options(const std::string& root, std::uint32_t keyframe_commands) {
  SessionOptions o;
  o.root = root;
  o.keyframe_commands = keyframe_commands;
  o.keyframe_interval_s = 3600;
  return o;
}

}  // namespace

TEST_CASE("durable session: a killed run resumes at its last seq and hash, from a keyframe") {
  TempDir root;
  Run run;
  const replica::Scene start;
  auto s = DurableSession::open(options(root.path, 10), record::CaptureInfo{}, start, nullptr);
  REQUIRE(s.ok());
  s.value()->install(run.hooks);
  run.batch(run.core.start());
  run.radius_changes(25);
  const std::string dir = s.value()->dir();
  const std::uint64_t seq = run.core.last_seq();
  const std::uint64_t hash = run.core.scene().hash();
  s.value()->stop_as_killed();  // the files as a SIGKILL leaves them: no END chunk
  int keyframes = 0;
  for (const auto& f : fs::directory_iterator(dir)) keyframes += f.path().extension() == ".snap";

  auto r = resume_session(dir);
  REQUIRE(r.ok());
  CHECK(r.value().point->log.last_seq() == seq);
  CHECK(r.value().point->scene.hash() == hash);
  CHECK(r.value().point->log.entries == run.core.log().entries);
  CHECK(r.value().keyframe_seq > 0);
  CHECK_FALSE(r.value().cut.has_value());
  CHECK(keyframes >= 1);
  CHECK(keyframes <= 2);

  // The resumed run continues the same log: seq goes on, and a finished log replays.
  Run resumed;
  resumed.core.resume(std::move(r.value().point->scene), r.value().point->log);
  auto again =
      DurableSession::open(options(root.path, 10), record::CaptureInfo{}, start, &r.value());
  REQUIRE(again.ok());
  again.value()->install(resumed.hooks);
  resumed.radius_changes(3);
  CHECK(resumed.core.last_seq() == seq + 3);
  REQUIRE(again.value()->finish().ok());
  auto bytes = record::read_file(dir + "/master.clog");
  REQUIRE(bytes.ok());
  const auto read = record::read_command_log(bytes.value());
  REQUIRE(read.complete());
  CHECK(read.log.entries == resumed.core.log().entries);

  // A finished session is not resumed.
  auto finished = resume_session(dir);
  REQUIRE_FALSE(finished.ok());
  CHECK(finished.error().message() == dir + "/master.clog: the session ended at seq " +
                                          std::to_string(seq + 3) +
                                          " (its log is finished); nothing to resume");
}

TEST_CASE("durable session: a keyframe the log disagrees with is skipped for an older one") {
  TempDir root;
  Run run;
  const replica::Scene start;
  auto s = DurableSession::open(options(root.path, 1000), record::CaptureInfo{}, start, nullptr);
  REQUIRE(s.ok());
  s.value()->install(run.hooks);
  run.batch(run.core.start());
  run.radius_changes(4);
  const std::string dir = s.value()->dir();
  s.value()->stop_as_killed();
  // A keyframe at the last seq with a wrong hash, one past the log's end.
  const std::uint64_t seq = run.core.last_seq();
  REQUIRE(
      record::write_file(dir + "/" + record::keyframe_file_name(seq),
                         record::encode_keyframe_file({seq, 0x1234, run.core.scene().to_bytes()}))
          .ok());
  REQUIRE(
      record::write_file(dir + "/" + record::keyframe_file_name(seq + 5),
                         record::encode_keyframe_file({seq + 5, 0x1, run.core.scene().to_bytes()}))
          .ok());
  auto r = resume_session(dir);
  REQUIRE(r.ok());
  CHECK(r.value().keyframe_seq == 0);  // the log's own initial keyframe
  CHECK(r.value().point->scene.hash() == run.core.scene().hash());
}

TEST_CASE("durable session: a corrupt log tail is cut with its file and offset") {
  TempDir root;
  Run run;
  const replica::Scene start;
  auto s = DurableSession::open(options(root.path, 1000), record::CaptureInfo{}, start, nullptr);
  REQUIRE(s.ok());
  s.value()->install(run.hooks);
  run.batch(run.core.start());
  run.radius_changes(3);
  const std::string dir = s.value()->dir();
  s.value()->stop_as_killed();
  const std::string wal = dir + "/master.clog";
  const auto size = fs::file_size(wal);
  {
    std::fstream f(wal, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 2));
    f.put('\x7f');
  }
  auto r = resume_session(dir);
  REQUIRE(r.ok());
  REQUIRE(r.value().cut.has_value());
  const std::uint64_t at = r.value().read.intact_bytes;
  CHECK(r.value().cut->rfind(wal + ": command log chunk ", 0) == 0);
  CHECK(r.value().cut->find(" at offset " + std::to_string(at) + ": bad checksum: ") !=
        std::string::npos);
  CHECK(r.value().cut->find("; cut at byte " + std::to_string(at) + " after seq " +
                            std::to_string(run.core.last_seq() - 1) + ", the last intact record") !=
        std::string::npos);
  CHECK(r.value().point->log.last_seq() == run.core.last_seq() - 1);
}

TEST_CASE("durable session: rotation keeps the newest folders and never the running one") {
  TempDir root;
  for (const char* name :
       {"20260101-000000-1", "20260102-000000-1", "20260103-000000-1", "20260104-000000-1"}) {
    fs::create_directories(root.path + "/" + name);
    std::ofstream(root.path + "/" + name + "/master.clog") << std::string(1000, 'x');
  }
  fs::create_directories(root.path + "/not-a-session");
  const auto removed = rotate_sessions(root.path, 2, 1u << 30, root.path + "/20260104-000000-1");
  REQUIRE(removed.size() == 2);
  CHECK(fs::path(removed[0]).filename() == "20260101-000000-1");
  CHECK(fs::path(removed[1]).filename() == "20260102-000000-1");
  CHECK(fs::exists(root.path + "/not-a-session"));
  // The size cap: 1500 bytes leave room for one folder of 1000, so one more goes; the
  // running one (the older here) stays.
  const auto capped = rotate_sessions(root.path, 20, 1500, root.path + "/20260103-000000-1");
  REQUIRE(capped.size() == 1);
  CHECK(fs::path(capped[0]).filename() == "20260104-000000-1");
  auto newest = newest_session(root.path);
  REQUIRE(newest.ok());
  CHECK(fs::path(newest.value()).filename() == "20260103-000000-1");
  auto none = newest_session(root.path + "/not-a-session");
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message() ==
        root.path + "/not-a-session: no session folder (none holds master.clog)");
}
