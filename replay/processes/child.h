// The child programs of `imc-replay run --processes`: fork/exec with stdout to a pipe
// and stderr to a log file, non-blocking reads of what they print, reaping, and a stop
// that escalates SIGTERM to SIGKILL. A child dies with this process (PR_SET_PDEATHSIG),
// so a killed imc-replay leaves no orphans. POSIX only; single-threaded.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

#include "base/error.h"

namespace imc::replay::processes {

struct Child {
  std::string name;
  pid_t pid = -1;
  int out_fd = -1;  // read end of its stdout
  std::string out;  // its stdout so far
  std::string err_path;
  bool exited = false;
  int code = 0;  // exit status, or 128 + signal
};

// Forks and execs `argv` (argv[0] a path) with stdout to a pipe and stderr to
// `c.err_path`; the error names the call that failed ("fork: Resource temporarily
// unavailable"). A failed exec shows as exit status 127 and a line in the log.
[[nodiscard]] base::Status spawn(Child& c, const std::vector<std::string>& argv);

// Reads what the children printed (waiting up to `wait_ms` for something) and reaps
// the ones that exited.
void pump(std::vector<Child>& children, int wait_ms);

// SIGTERM to every child still running, then SIGKILL to those left after `grace_ms`;
// every child is reaped before this returns.
void stop_all(std::vector<Child>& children, int grace_ms);

// "exited with status 3", "was killed by signal 9".
[[nodiscard]] std::string describe_exit(const Child& c);

// The last `lines` lines of a text file, each indented by four spaces.
[[nodiscard]] std::string tail_of(const std::string& path, std::size_t lines);

}  // namespace imc::replay::processes
