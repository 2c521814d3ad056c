// A program started by a test: stdout and stderr on pipes (or stderr merged into
// stdout), optionally without some environment variables; bounded reads and waits so a
// broken program fails the test instead of hanging it; killed and reaped on destruction
// so an early test failure leaves no orphan. POSIX only (posix_spawn).
#pragma once

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace imc::test {

struct ChildOptions {
  bool merge_stderr = false;          // stderr goes to the stdout pipe
  std::vector<std::string> drop_env;  // e.g. {"DISPLAY"}: started without these
};

class ChildProcess {
 public:
  ChildProcess(const std::string& path, const std::vector<std::string>& args,
               const ChildOptions& options = {}) {
    int o[2], e[2];
    if (pipe(o) != 0 || pipe(e) != 0) throw std::runtime_error("child_process: pipe() failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, o[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, options.merge_stderr ? o[1] : e[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, o[0]);
    posix_spawn_file_actions_addclose(&actions, e[0]);

    std::vector<std::string> env_copy;
    for (char** p = environ; *p != nullptr; ++p) {
      bool keep = true;
      for (const auto& name : options.drop_env)
        if (std::strncmp(*p, (name + "=").c_str(), name.size() + 1) == 0) keep = false;
      if (keep) env_copy.emplace_back(*p);
    }
    std::vector<char*> env;
    for (auto& s : env_copy) env.push_back(s.data());
    env.push_back(nullptr);

    std::string program = path;
    std::vector<std::string> copy = args;
    std::vector<char*> argv{program.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
    close(o[1]);
    close(e[1]);
    out_ = o[0];
    err_ = e[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("child_process: cannot start " + path + ": " + std::strerror(rc));
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) close(out_);
    if (err_ >= 0) close(err_);
  }

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] int out_fd() const { return out_; }
  [[nodiscard]] int err_fd() const { return err_; }

  // stdout up to the first '\n' (`line`) or to EOF, bounded by `limit`.
  std::string read_out(bool line, std::chrono::milliseconds limit) {
    return read_fd(out_, line, limit);
  }
  std::string read_err(bool line, std::chrono::milliseconds limit) {
    return read_fd(err_, line, limit);
  }

  // Sends `sig`; false when the child is already reaped or the call fails.
  bool signal(int sig) { return pid_ > 0 && kill(pid_, sig) == 0; }

  // The exit status, bounded by `limit`; -1 on timeout or when killed by a signal.
  int wait_exit(std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (pid_ > 0 && std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      poll(nullptr, 0, 10);
    }
    return -1;
  }

  // Reads `fd` to EOF, or up to the first '\n' when `line`; bounded by `limit`.
  static std::string read_fd(int fd, bool line, std::chrono::milliseconds limit) {
    std::string text;
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      char c[4096];
      const ssize_t n = ::read(fd, c, line ? 1 : sizeof c);
      if (n <= 0) break;
      text.append(c, static_cast<std::size_t>(n));
      if (line && text.back() == '\n') break;
    }
    return text;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  int err_ = -1;
};

}  // namespace imc::test
