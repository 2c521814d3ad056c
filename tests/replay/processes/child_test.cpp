// The child processes of run --processes (replay/processes/child.h) with /bin/sh as
// the child: what it prints is collected, its exit status and signal are named, and
// stop_all ends one that ignores SIGTERM.
#include "replay/processes/child.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

namespace imc::replay::processes {

namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "replay_processes";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Child shell(const std::string& name, const std::string& script, std::vector<Child>& all) {
  Child c;
  c.name = name;
  c.err_path = scratch(name + ".err");
  all.push_back(std::move(c));
  REQUIRE(spawn(all.back(), {"/bin/sh", "-c", script}).ok());
  return all.back();
}

void wait_exited(std::vector<Child>& all) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until &&
         !std::all_of(all.begin(), all.end(), [](const Child& c) { return c.exited; })) {
    pump(all, 20);
  }
  pump(all, 0);
}

}  // namespace

TEST_CASE("child: stdout is collected, stderr goes to the log, the exit status is kept") {
  std::vector<Child> all;
  (void)shell("talker", "echo 'listening on 127.0.0.1:4321'; echo oops >&2; exit 3", all);
  wait_exited(all);
  REQUIRE(all[0].exited);
  CHECK(all[0].code == 3);
  CHECK(describe_exit(all[0]) == "exited with status 3");
  CHECK(all[0].out == "listening on 127.0.0.1:4321\n");
  CHECK(tail_of(all[0].err_path, 8) == "    oops\n");
  stop_all(all, 100);
}

TEST_CASE("child: stop_all kills a child that ignores SIGTERM, and names the signal") {
  std::vector<Child> all;
  (void)shell("stubborn", "trap '' TERM; echo ready; while :; do sleep 1; done", all);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until && all[0].out.empty()) pump(all, 20);
  CHECK(all[0].out == "ready\n");
  stop_all(all, 200);
  CHECK(all[0].exited);
  CHECK(all[0].code == 128 + 9);
  CHECK(describe_exit(all[0]) == "was killed by signal 9");
  CHECK(all[0].out_fd == -1);
}

TEST_CASE("child: a program that cannot be executed exits 127 with the reason logged") {
  std::vector<Child> all;
  Child c;
  c.name = "missing";
  c.err_path = scratch("missing.err");
  all.push_back(c);
  REQUIRE(spawn(all.back(), {"/nonexistent/program"}).ok());
  wait_exited(all);
  CHECK(all[0].code == 127);
  CHECK(tail_of(all[0].err_path, 1) ==
        "    exec /nonexistent/program: No such file or directory\n");
}

TEST_CASE("child: tail_of keeps the last lines of a log") {
  const std::string path = scratch("long.log");
  std::ofstream(path) << "1\n2\n3\n4\n";
  CHECK(tail_of(path, 2) == "    3\n    4\n");
  CHECK(tail_of(path, 9) == "    1\n    2\n    3\n    4\n");
  CHECK(tail_of(scratch("none.log"), 3).empty());
}

}  // namespace imc::replay::processes
