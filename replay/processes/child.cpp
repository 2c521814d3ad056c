#include "replay/processes/child.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace imc::replay::processes {

using Clock = std::chrono::steady_clock;

std::string describe_exit(const Child& c) {
  if (c.code > 128) return "was killed by signal " + std::to_string(c.code - 128);
  return "exited with status " + std::to_string(c.code);
}

base::Status spawn(Child& c, const std::vector<std::string>& argv) {
  auto failed = [](const char* what) {
    return base::Error{
        base::ErrorKind::io, "", {}, std::string(what) + ": " + std::strerror(errno)};
  };
  int fds[2];
  if (pipe(fds) != 0) return failed("pipe");
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const base::Error e = failed("fork");
    close(fds[0]);
    close(fds[1]);
    return e;
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    const int err = open(c.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (err < 0 || in < 0) _exit(127);
    dup2(fds[1], 1);
    dup2(err, 2);
    dup2(in, 0);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "exec %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  c.pid = pid;
  c.out_fd = fds[0];
  return base::Ok{};
}

void pump(std::vector<Child>& children, int wait_ms) {
  std::vector<pollfd> pfds;
  for (const Child& c : children) {
    if (c.out_fd >= 0) pfds.push_back({c.out_fd, POLLIN, 0});
  }
  if (!pfds.empty()) {
    (void)poll(pfds.data(), pfds.size(), wait_ms);
  } else if (wait_ms > 0) {
    usleep(static_cast<useconds_t>(wait_ms) * 1000);
  }
  for (Child& c : children) {
    if (c.out_fd < 0) continue;
    char buf[4096];
    for (;;) {
      const ssize_t n = read(c.out_fd, buf, sizeof buf);
      if (n > 0) {
        c.out.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        close(c.out_fd);
        c.out_fd = -1;
      }
      break;
    }
  }
  for (Child& c : children) {
    if (c.exited || c.pid < 0) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.exited = true;
      c.code = WIFEXITED(status) ? WEXITSTATUS(status)
                                 : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    }
  }
}

void stop_all(std::vector<Child>& children, int grace_ms) {
  for (Child& c : children) {
    if (c.pid > 0 && !c.exited) kill(c.pid, SIGTERM);
  }
  const auto deadline = Clock::now() + std::chrono::milliseconds(grace_ms);
  while (Clock::now() < deadline &&
         std::any_of(children.begin(), children.end(),
                     [](const Child& c) { return c.pid > 0 && !c.exited; })) {
    pump(children, 20);
  }
  for (Child& c : children) {
    if (c.pid > 0 && !c.exited) {
      kill(c.pid, SIGKILL);
      int status = 0;
      waitpid(c.pid, &status, 0);
      c.exited = true;
      c.code = 128 + SIGKILL;
    }
    if (c.out_fd >= 0) {
      close(c.out_fd);
      c.out_fd = -1;
    }
  }
}

std::string tail_of(const std::string& path, std::size_t lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  std::string line;
  while (std::getline(in, line)) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += "    " + all[i] + "\n";
  return out;
}

}  // namespace imc::replay::processes
