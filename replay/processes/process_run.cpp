#include "replay/processes/process_run.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "base/error.h"
#include "base/json.h"
#include "config/config.h"
#include "master/master_replay.h"
#include "protocol/bytes.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "replay/log.h"

namespace imc::replay::processes {

namespace {

using imc::base::json_escape;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  g_signal = sig;
}

struct Child {
  std::string name;
  pid_t pid = -1;
  int out_fd = -1;  // read end of its stdout
  std::string out;  // its stdout so far
  std::string err_path;
  bool exited = false;
  int code = 0;  // exit status, or 128 + signal
};

std::string describe_exit(const Child& c) {
  if (c.code > 128) return "was killed by signal " + std::to_string(c.code - 128);
  return "exited with status " + std::to_string(c.code);
}

// Forks and execs `argv` with stdout to a pipe and stderr to `err_path`. The child
// dies with this process (PR_SET_PDEATHSIG), so a killed imc-replay leaves no orphans.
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

// Reads what the children printed (waiting up to `wait_ms` for something) and reaps
// the ones that exited.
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

// SIGTERM to every child still running, then SIGKILL to those left after `grace_ms`;
// every child is reaped before this returns.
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

// The "listening on HOST:PORT" line's port, once printed.
std::optional<std::uint16_t> listening_port(const std::string& out) {
  const auto at = out.find("listening on ");
  if (at == std::string::npos) return std::nullopt;
  const auto eol = out.find('\n', at);
  if (eol == std::string::npos) return std::nullopt;
  const auto colon = out.rfind(':', eol);
  if (colon == std::string::npos || colon < at) return std::nullopt;
  const long port = std::strtol(out.substr(colon + 1, eol - colon - 1).c_str(), nullptr, 10);
  if (port <= 0 || port > 65535) return std::nullopt;
  return static_cast<std::uint16_t>(port);
}

struct Final {
  std::uint64_t seq = 0;
  std::uint64_t hash = 0;
};

// The `final seq=N hash=0x...` line a program printed at exit.
std::optional<Final> final_line(const std::string& out) {
  std::size_t at = out.rfind("final seq=");
  if (at == std::string::npos || (at > 0 && out[at - 1] != '\n')) return std::nullopt;
  Final f;
  char* end = nullptr;
  f.seq = std::strtoull(out.c_str() + at + 10, &end, 10);
  const std::string rest(end);
  if (rest.rfind(" hash=0x", 0) != 0) return std::nullopt;
  f.hash = std::strtoull(rest.c_str() + 8, &end, 16);
  return f;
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

fs::path own_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path(".") : exe.parent_path();
}

}  // namespace

int run_processes(const ProcessRunOptions& o) {
  const auto started = Clock::now();
  // The capture, as the in-process replay sees it (a leading slice with --seconds).
  auto bytes = record::read_file(o.capture_path);
  if (!bytes) {
    log(Level::error, bytes.error().message());
    return kExitUsage;
  }
  record::CaptureRead read = record::read_capture(bytes.value());
  if (!read.has_header) {
    log(Level::error, o.capture_path + ": " + read.error->message());
    return kExitDamaged;
  }
  int status = kExitOk;
  if (read.error) {
    log(Level::error, o.capture_path + ": " + read.error->message() + " (replaying the " +
                          std::to_string(read.capture.events.size()) + " events before it)");
    status = kExitDamaged;
  }
  record::Capture capture = std::move(read.capture);
  if (o.seconds > 0.0) {
    const auto limit = static_cast<std::uint64_t>(o.seconds * 1e6);
    std::erase_if(capture.events, [&](const record::InputEvent& e) { return e.time_us >= limit; });
  }
  auto reference = master::run_master(capture);
  if (!reference) {
    log(Level::error, reference.error().message());
    return kExitUsage;
  }
  const std::uint64_t ref_seq =
      reference.value().log.empty()
          ? 0
          : protocol::sequence_number(reference.value().log.back().command);
  std::uint64_t ref_hash = reference.value().final_hash;
  if (!o.expect_hash.empty()) ref_hash = std::strtoull(o.expect_hash.c_str(), nullptr, 16);

  // The room configuration the capture was made in (the bundled one when it has none);
  // the master takes its quality from it.
  if (capture.info.config_toml.empty()) {
    auto fallback = record::read_file(IMC_DEFAULT_CONFIG);
    if (!fallback) {
      log(Level::error, fallback.error().message());
      return kExitUsage;
    }
    capture.info.config_toml.assign(fallback.value().begin(), fallback.value().end());
  }
  std::optional<config::Config> room;
  {
    auto loaded =
        config::load_string(capture.info.config_toml, o.capture_path + " (its configuration)");
    if (!loaded.ok()) {
      log(Level::error, loaded.error().message());
      return kExitUsage;
    }
    room = loaded.value();
    if (static_cast<float>(room->quality_edge_length_m) != capture.info.quality_edge_length_m) {
      log(Level::error,
          o.capture_path + ": its quality " + std::to_string(capture.info.quality_edge_length_m) +
              " m differs from its configuration's " + std::to_string(room->quality_edge_length_m) +
              " m; imc-master takes the quality from the configuration");
      return kExitUsage;
    }
  }
  std::vector<std::pair<std::uint32_t, std::string>> extra;
  for (const std::string& a : o.replica_args) {
    const auto colon = a.find(':');
    char* end = nullptr;
    const unsigned long i = colon == std::string::npos ? 0 : std::strtoul(a.c_str(), &end, 10);
    if (colon == std::string::npos || end != a.c_str() + colon || i >= o.replicas) {
      log(Level::error, "--replica-arg '" + a + "': expected I:ARG with I below --replicas " +
                            std::to_string(o.replicas));
      return kExitUsage;
    }
    extra.emplace_back(static_cast<std::uint32_t>(i), a.substr(colon + 1));
  }

  const fs::path bin = o.bin_dir.empty() ? own_dir() : fs::path(o.bin_dir);
  for (const char* program : {"imc-tracksim", "imc-master", "imc-replica"}) {
    if (access((bin / program).c_str(), X_OK) != 0) {
      log(Level::error, (bin / program).string() +
                            ": not found or not executable (--processes runs the programs "
                            "beside imc-replay)");
      return kExitUsage;
    }
  }
  std::string tmpl = (fs::temp_directory_path() / "imc-replay-processes.XXXXXX").string();
  if (!mkdtemp(tmpl.data())) {
    log(Level::error, tmpl + ": cannot create: " + std::strerror(errno));
    return kExitUsage;
  }
  const fs::path work = tmpl;
  const fs::path capture_file = work / "session.capture";
  if (auto s = record::write_file(capture_file.string(), record::encode_capture(capture)); !s) {
    log(Level::error, s.error().message());
    return kExitUsage;
  }
  std::vector<std::string> config_args;
  if (room) {
    const fs::path cfg = work / "room.toml";
    const std::string& t = capture.info.config_toml;
    if (auto s = record::write_file(
            cfg.string(), std::span(reinterpret_cast<const std::uint8_t*>(t.data()), t.size()));
        !s) {
      log(Level::error, s.error().message());
      return kExitUsage;
    }
    config_args = {"--config", cfg.string()};
  }

  g_signal = 0;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  std::vector<Child> children;
  children.reserve(2 + o.replicas);
  std::string failure;
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(o.timeout_s));
  auto start_child = [&](const std::string& name, std::vector<std::string> args) -> Child* {
    Child c;
    c.name = name;
    c.err_path = (work / (name + ".err")).string();
    args.insert(args.begin() + 1, config_args.begin(), config_args.end());
    children.push_back(std::move(c));
    if (auto spawned = spawn(children.back(), args); !spawned) {
      failure = name + ": " + spawned.error().message();
      return nullptr;
    }
    return &children.back();
  };
  // Waits for a child's "listening on" line; fails on a timeout or an early exit.
  auto wait_port = [&](std::size_t index) -> std::optional<std::uint16_t> {
    const auto until = std::min(deadline, Clock::now() + std::chrono::seconds(30));
    while (Clock::now() < until && !g_signal) {
      if (auto port = listening_port(children[index].out)) return port;
      if (children[index].exited) {
        failure = children[index].name + " " + describe_exit(children[index]) + " before listening";
        return std::nullopt;
      }
      pump(children, 20);
    }
    failure = g_signal ? "interrupted by signal " + std::to_string(g_signal)
                       : children[index].name + " printed no 'listening on' line in time";
    return std::nullopt;
  };

  const std::string rate = std::to_string(capture.info.tracking_rate_hz);
  std::optional<std::uint16_t> track_port, master_port;
  if (start_child("imc-tracksim", {(bin / "imc-tracksim").string(), "--bind", "127.0.0.1", "--port",
                                   "0", "--capture", capture_file.string()})) {
    track_port = wait_port(0);
  }
  if (track_port &&
      start_child("imc-master", {(bin / "imc-master").string(),
                                 "--headless",
                                 "--lockstep",
                                 "--wait-replicas",
                                 std::to_string(o.replicas),
                                 "--tracking",
                                 "127.0.0.1:" + std::to_string(*track_port),
                                 "--listen",
                                 "127.0.0.1:0",
                                 "--no-sync",
                                 "--rate",
                                 rate,
                                 "--session-start",
                                 record::format_utc(record::session_start_of(capture.info)),
                                 "--stall-timeout-ms",
                                 "600000",
                                 "--command-log",
                                 (work / "master.clog").string(),
                                 "--replica-queue-limit",
                                 std::to_string(1ull << 31),
                                 "--operator-events",
                                 capture_file.string()})) {
    master_port = wait_port(1);
  }
  if (master_port) {
    const std::size_t screens = room && !room->screens.empty() ? room->screens.size() : 0;
    for (std::uint32_t i = 0; i < o.replicas && failure.empty(); ++i) {
      std::vector<std::string> args{(bin / "imc-replica").string(), "--headless", "--master",
                                    "127.0.0.1:" + std::to_string(*master_port)};
      const std::string screen =
          screens ? room->screens[(i / 2) % screens].name
                  : std::vector<std::string>{"front", "left", "right", "floor"}[(i / 2) % 4];
      args.insert(args.end(), {"--screen", screen, "--eye", i % 2 ? "right" : "left"});
      for (const auto& [r, arg] : extra) {
        if (r == i) args.push_back(arg);
      }
      start_child("replica" + std::to_string(i), args);
    }
  }
  // The session: until the master and every replica exited (the tracking server stays).
  while (failure.empty()) {
    pump(children, 50);
    if (g_signal) {
      failure = "interrupted by signal " + std::to_string(g_signal);
      break;
    }
    bool running = false;
    for (std::size_t i = 0; i < children.size(); ++i) {
      const Child& c = children[i];
      if (!c.exited) {
        if (i > 0) running = true;
        continue;
      }
      if (i == 0 || c.code != 0) {
        failure = c.name + " " + describe_exit(c) + (i == 0 ? " during the session" : "");
        break;
      }
    }
    if (!failure.empty() || !running) break;
    if (Clock::now() >= deadline) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", o.timeout_s);
      failure = std::string("timed out after ") + limit + " s; still running:";
      for (std::size_t i = 1; i < children.size(); ++i) {
        if (!children[i].exited) failure += " " + children[i].name;
      }
    }
  }
  stop_all(children, 3000);
  for (int i = 0; i < 4 && std::any_of(children.begin(), children.end(),
                                       [](const Child& c) { return c.out_fd >= 0; });
       ++i) {
    pump(children, 0);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();

  // The proof: every program's final line against the in-process replay's.
  std::vector<std::optional<Final>> finals;
  std::size_t same = 0;
  for (std::size_t i = 1; i < children.size(); ++i) {
    finals.push_back(final_line(children[i].out));
    if (finals.back() && finals.back()->seq == ref_seq && finals.back()->hash == ref_hash) ++same;
  }
  const std::size_t instances = 1 + o.replicas;
  // The master's command log, command by command, against the in-process one: the
  // hashes cannot see what is not replicated state (e.g. a LOAD_MESH's name).
  std::string log_check;
  bool log_same = false;
  if (failure.empty()) {
    auto clog = record::read_file((work / "master.clog").string());
    if (!clog) {
      log_check = clog.error().message();
    } else {
      const record::CommandLogRead lr = record::read_command_log(clog.value());
      const auto& want = reference.value().log;
      const auto& got = lr.log.entries;
      std::size_t i = 0;
      while (i < want.size() && i < got.size() && got[i].command == want[i].command &&
             got[i].post_hash == want[i].post_hash) {
        ++i;
      }
      if (lr.error) {
        log_check = "the master's command log: " + lr.error->message();
      } else if (i == want.size() && i == got.size()) {
        log_same = true;
        log_check = "identical (" + std::to_string(i) + " commands)";
      } else if (i < want.size() && i < got.size()) {
        log_check = "differs first at seq " +
                    std::to_string(protocol::sequence_number(want[i].command)) + " (" +
                    std::string(protocol::command_name(want[i].command)) + " in-process, " +
                    std::string(protocol::command_name(got[i].command)) + " from imc-master)";
      } else {
        log_check = "imc-master logged " + std::to_string(got.size()) +
                    " commands, the in-process replay " + std::to_string(want.size());
      }
    }
  }
  const bool identical =
      failure.empty() && finals.size() == instances && same == instances && log_same;
  auto hex = [](std::uint64_t v) { return protocol::hex64(v); };
  if (o.json) {
    std::printf(
        "{\"capture\":\"%s\",\"mode\":\"processes\",\"events\":%zu,\"commands\":%zu,\"wall_s\":%."
        "3f,"
        "\"in_process\":{\"seq\":%llu,\"hash\":\"%s\"},\"instances\":[",
        json_escape(o.capture_path).c_str(), capture.events.size(), reference.value().log.size(),
        wall_s, static_cast<unsigned long long>(ref_seq), hex(ref_hash).c_str());
    for (std::size_t i = 0; i < finals.size(); ++i) {
      std::printf("%s{\"name\":\"%s\",\"exit\":%d", i ? "," : "", children[i + 1].name.c_str(),
                  children[i + 1].code);
      if (finals[i]) {
        std::printf(",\"seq\":%llu,\"hash\":\"%s\"",
                    static_cast<unsigned long long>(finals[i]->seq), hex(finals[i]->hash).c_str());
      }
      std::printf("}");
    }
    std::printf("],\"command_log\":\"%s\",\"identical\":%s,\"failure\":\"%s\"}\n",
                json_escape(log_check).c_str(), identical ? "true" : "false",
                json_escape(failure).c_str());
  } else {
    std::printf(
        "capture %s: %zu events, %zu commands, through imc-tracksim, imc-master and %u imc-replica "
        "processes over loopback in %.2f s\n",
        o.capture_path.c_str(), capture.events.size(), reference.value().log.size(), o.replicas,
        wall_s);
    std::printf("  in-process seq=%llu hash=%s%s\n", static_cast<unsigned long long>(ref_seq),
                hex(ref_hash).c_str(), o.expect_hash.empty() ? "" : "  (given by --expect-hash)");
    for (std::size_t i = 0; i < finals.size(); ++i) {
      const std::string label = i == 0 ? "master    " : "replica " + std::to_string(i - 1) + " ";
      if (finals[i]) {
        const bool ok = finals[i]->seq == ref_seq && finals[i]->hash == ref_hash;
        std::printf("  %s seq=%llu hash=%s%s\n", label.c_str(),
                    static_cast<unsigned long long>(finals[i]->seq), hex(finals[i]->hash).c_str(),
                    ok ? "" : "  DIFFERS");
      } else {
        std::printf("  %s no final line (%s)\n", label.c_str(),
                    describe_exit(children[i + 1]).c_str());
      }
    }
    if (!log_check.empty())
      std::printf("  master's command log vs in-process: %s\n", log_check.c_str());
    std::printf("identical: %s (%zu/%zu instances%s)\n", identical ? "yes" : "no", same, instances,
                failure.empty() && !log_same ? "; the master's command log differs" : "");
    if (!failure.empty()) std::printf("failure: %s\n", failure.c_str());
  }
  if (!identical) {
    for (const Child& c : children) {
      log(Level::warn, c.name + " (" + describe_exit(c) + "), last lines of " + c.err_path + ":\n" +
                           tail_of(c.err_path, 8));
    }
    log(Level::error, "logs kept in " + work.string());
    return kExitMismatch;
  }
  if (o.keep_logs) {
    log(Level::info, "logs kept in " + work.string());
  } else {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  return status;
}

}  // namespace imc::replay::processes
