// imc-replay run CAPTURE --processes: the nine-instance proof through the real programs
// over loopback. imc-tracksim --capture serves the capture's replies in lockstep,
// imc-master --lockstep --wait-replicas N turns them into commands as fast as they come
// (frames stamped with the capture's times, so the command log is the in-process one),
// N imc-replica --headless apply them; every program prints `final seq=N hash=0x...` at
// exit, and those N+1 lines are compared with each other and with the in-process
// replay's final hash. Children are found beside the running imc-replay, die with it
// (PR_SET_PDEATHSIG) and are killed by pid on every failure path (a timeout, a child
// exiting early or with an error, SIGINT/SIGTERM). POSIX only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace imc::replay::processes {

struct ProcessRunOptions {
  std::string capture_path;
  std::uint32_t replicas = 8;
  double seconds = 0.0;      // > 0: only the capture's events before this time (a leading slice)
  double timeout_s = 600.0;  // the whole run, start to the last exit
  bool json = false;
  std::string bin_dir;     // empty: the directory of the running imc-replay
  bool keep_logs = false;  // keep the children's logs (also kept when the run fails)
  // Test-only: "I:ARG" adds ARG to replica I's command line (e.g. 3:--protocol-version=2).
  std::vector<std::string> replica_args;
  // Test-only: compare the nine with this hash instead of the in-process replay's.
  std::string expect_hash;
};

int run_processes(const ProcessRunOptions& o);

}  // namespace imc::replay::processes
