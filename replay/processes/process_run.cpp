#include "replay/processes/process_run.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>

#include "base/error.h"
#include "config/config.h"
#include "master/master_replay.h"
#include "protocol/bytes.h"
#include "record/civil_time.h"
#include "record/command_log.h"
#include "record/file_io.h"
#include "replay/log.h"
#include "replay/processes/child.h"
#include "replay/processes/program_lines.h"
#include "replay/processes/session_plan.h"
#include "replay/processes/session_report.h"

namespace imc::replay::processes {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  g_signal = sig;
}

fs::path own_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path(".") : exe.parent_path();
}

// What the run compares against and gives the programs, prepared before any starts.
struct Prepared {
  record::Capture capture;  // a leading slice with --seconds
  master::MasterRun reference;
  FinalLine expected;
  int status = kExitOk;  // kExitDamaged when the capture was cut short
  SessionPlan plan;
  fs::path work;  // the run's folder: the capture, room.toml, the logs
};

// The capture as the in-process replay sees it, and that replay; the error is logged
// and is the exit status.
std::optional<Prepared> read_reference(const ProcessRunOptions& o, int& exit_status) {
  exit_status = kExitUsage;
  auto bytes = record::read_file(o.capture_path);
  if (!bytes) {
    log(Level::error, bytes.error().message());
    return std::nullopt;
  }
  record::CaptureRead read = record::read_capture(bytes.value());
  if (!read.has_header) {
    log(Level::error, o.capture_path + ": " + read.error->message());
    exit_status = kExitDamaged;
    return std::nullopt;
  }
  Prepared p;
  if (read.error) {
    log(Level::error, o.capture_path + ": " + read.error->message() + " (replaying the " +
                          std::to_string(read.capture.events.size()) + " events before it)");
    p.status = kExitDamaged;
  }
  p.capture = std::move(read.capture);
  if (o.seconds > 0.0) {
    const auto limit = static_cast<std::uint64_t>(o.seconds * 1e6);
    std::erase_if(p.capture.events,
                  [&](const record::InputEvent& e) { return e.time_us >= limit; });
  }
  auto reference = master::run_master(p.capture);
  if (!reference) {
    log(Level::error, reference.error().message());
    return std::nullopt;
  }
  p.reference = std::move(reference.value());
  p.expected.seq =
      p.reference.log.empty() ? 0 : protocol::sequence_number(p.reference.log.back().command);
  p.expected.hash = p.reference.final_hash;
  if (!o.expect_hash.empty()) p.expected.hash = std::strtoull(o.expect_hash.c_str(), nullptr, 16);
  return p;
}

// The room configuration the capture was made in (the bundled one when it has none);
// the master takes its quality from it, so the two must agree.
base::Result<config::Config> capture_room(record::Capture& capture, const std::string& path) {
  if (capture.info.config_toml.empty()) {
    auto fallback = record::read_file(IMC_DEFAULT_CONFIG);
    if (!fallback) return std::move(fallback).error();
    capture.info.config_toml.assign(fallback.value().begin(), fallback.value().end());
  }
  auto room = config::load_string(capture.info.config_toml, path + " (its configuration)");
  if (!room) return std::move(room).error();
  if (static_cast<float>(room->quality_edge_length_m) != capture.info.quality_edge_length_m) {
    return base::Error{base::ErrorKind::bad_value,
                       path,
                       {},
                       "its quality " + std::to_string(capture.info.quality_edge_length_m) +
                           " m differs from its configuration's " +
                           std::to_string(room->quality_edge_length_m) +
                           " m; imc-master takes the quality from the configuration"};
  }
  return room;
}

base::Status write_text(const fs::path& path, const std::string& text) {
  return record::write_file(
      path.string(), std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

// The programs, the run's folder and the files the programs read; logged on failure.
base::Status prepare_session(const ProcessRunOptions& o, Prepared& p) {
  auto room = capture_room(p.capture, o.capture_path);
  if (!room) return std::move(room).error();
  auto extra = parse_replica_args(o.replica_args, o.replicas);
  if (!extra) return std::move(extra).error();
  const fs::path bin = o.bin_dir.empty() ? own_dir() : fs::path(o.bin_dir);
  for (const char* program : {"imc-tracksim", "imc-master", "imc-replica"}) {
    if (access((bin / program).c_str(), X_OK) != 0) {
      return base::Error{base::ErrorKind::io,
                         (bin / program).string(),
                         {},
                         "not found or not executable (--processes runs the programs beside "
                         "imc-replay)"};
    }
  }
  std::string tmpl = (fs::temp_directory_path() / "imc-replay-processes.XXXXXX").string();
  if (!mkdtemp(tmpl.data())) {
    return base::Error{
        base::ErrorKind::io, tmpl, {}, std::string("cannot create: ") + std::strerror(errno)};
  }
  p.work = tmpl;
  SessionPlan& plan = p.plan;
  plan.bin_dir = bin.string();
  plan.capture_file = (p.work / "session.capture").string();
  plan.command_log = (p.work / "master.clog").string();
  plan.replicas = o.replicas;
  plan.rate_hz = p.capture.info.tracking_rate_hz;
  plan.session_start = record::format_utc(record::session_start_of(p.capture.info));
  for (const config::Screen& s : room->screens) plan.screens.push_back(s.name);
  plan.replica_args = std::move(extra.value());
  if (auto s = record::write_file(plan.capture_file, record::encode_capture(p.capture)); !s)
    return s;
  const fs::path cfg = p.work / "room.toml";
  if (auto s = write_text(cfg, p.capture.info.config_toml); !s) return s;
  plan.config = {"--config", cfg.string()};
  return base::Ok{};
}

// The session's programs and how far they got; `failure` says what went wrong.
class Session {
 public:
  Session(const Prepared& p, double timeout_s, Clock::time_point started)
      : p_(p),
        timeout_s_(timeout_s),
        deadline_(started + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(timeout_s))) {
    children_.reserve(2 + p.plan.replicas);
  }

  // Starts the tracking server, then the master, then the replicas, each once the one
  // before listens; then waits until the master and every replica exited.
  void run() {
    if (start("imc-tracksim", tracksim_argv(p_.plan))) {
      if (auto track = wait_port(0)) {
        if (start("imc-master", master_argv(p_.plan, *track))) {
          if (auto master = wait_port(1)) {
            for (std::uint32_t i = 0; i < p_.plan.replicas && failure_.empty(); ++i)
              start("replica" + std::to_string(i), replica_argv(p_.plan, i, *master));
          }
        }
      }
    }
    while (failure_.empty() && !session_over()) {
    }
    stop_all(children_, 3000);
    for (int i = 0; i < 4 && std::any_of(children_.begin(), children_.end(),
                                         [](const Child& c) { return c.out_fd >= 0; });
         ++i) {
      pump(children_, 0);
    }
  }

  [[nodiscard]] const std::vector<Child>& children() const { return children_; }
  [[nodiscard]] const std::string& failure() const { return failure_; }

 private:
  bool start(const std::string& name, const std::vector<std::string>& argv) {
    Child c;
    c.name = name;
    c.err_path = (p_.work / (name + ".err")).string();
    children_.push_back(std::move(c));
    if (auto spawned = spawn(children_.back(), argv); !spawned) {
      failure_ = name + ": " + spawned.error().message();
      return false;
    }
    return true;
  }

  // A child's "listening on" line; fails on a timeout or an early exit.
  std::optional<std::uint16_t> wait_port(std::size_t index) {
    const auto until = std::min(deadline_, Clock::now() + std::chrono::seconds(30));
    while (Clock::now() < until && !g_signal) {
      if (auto port = listening_port(children_[index].out)) return port;
      if (children_[index].exited) {
        failure_ =
            children_[index].name + " " + describe_exit(children_[index]) + " before listening";
        return std::nullopt;
      }
      pump(children_, 20);
    }
    failure_ = g_signal ? "interrupted by signal " + std::to_string(g_signal)
                        : children_[index].name + " printed no 'listening on' line in time";
    return std::nullopt;
  }

  // One turn of the wait; true when the master and every replica exited (the
  // tracking server stays) or a failure was recorded.
  bool session_over() {
    pump(children_, 50);
    if (g_signal) {
      failure_ = "interrupted by signal " + std::to_string(g_signal);
      return true;
    }
    bool running = false;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      const Child& c = children_[i];
      if (!c.exited) {
        if (i > 0) running = true;
        continue;
      }
      if (i == 0 || c.code != 0) {
        failure_ = c.name + " " + describe_exit(c) + (i == 0 ? " during the session" : "");
        return true;
      }
    }
    if (!running) return true;
    if (Clock::now() >= deadline_) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", timeout_s_);
      failure_ = std::string("timed out after ") + limit + " s; still running:";
      for (std::size_t i = 1; i < children_.size(); ++i) {
        if (!children_[i].exited) failure_ += " " + children_[i].name;
      }
      return true;
    }
    return false;
  }

  const Prepared& p_;
  double timeout_s_;
  Clock::time_point deadline_;
  std::vector<Child> children_;
  std::string failure_;
};

SessionResult verdict(const ProcessRunOptions& o, const Prepared& p, const Session& s,
                      double wall_s) {
  SessionResult r;
  r.capture_path = o.capture_path;
  r.events = p.capture.events.size();
  r.commands = p.reference.log.size();
  r.replicas = o.replicas;
  r.wall_s = wall_s;
  r.reference = p.expected;
  r.reference_given = !o.expect_hash.empty();
  for (std::size_t i = 1; i < s.children().size(); ++i) {
    const Child& c = s.children()[i];
    r.instances.push_back({c.name, c.code, describe_exit(c), final_line(c.out)});
  }
  r.failure = s.failure();
  if (r.failure.empty()) {
    auto clog = record::read_file(p.plan.command_log);
    r.log = clog ? compare_logs(p.reference.log, record::read_command_log(clog.value()))
                 : LogCheck{false, clog.error().message()};
  }
  return r;
}

}  // namespace

int run_processes(const ProcessRunOptions& o) {
  const auto started = Clock::now();
  int exit_status = kExitUsage;
  std::optional<Prepared> prepared = read_reference(o, exit_status);
  if (!prepared) return exit_status;
  Prepared& p = *prepared;
  if (auto ready = prepare_session(o, p); !ready) {
    log(Level::error, ready.error().message());
    return kExitUsage;
  }

  g_signal = 0;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  Session session(p, o.timeout_s, started);
  session.run();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  const SessionResult r = verdict(o, p, session, wall_s);
  std::fputs((o.json ? session_report_json(r) : session_report_text(r)).c_str(), stdout);
  if (!r.identical()) {
    for (const Child& c : session.children()) {
      log(Level::warn, c.name + " (" + describe_exit(c) + "), last lines of " + c.err_path + ":\n" +
                           tail_of(c.err_path, 8));
    }
    log(Level::error, "logs kept in " + p.work.string());
    return kExitMismatch;
  }
  if (o.keep_logs) {
    log(Level::info, "logs kept in " + p.work.string());
  } else {
    std::error_code ec;
    fs::remove_all(p.work, ec);
  }
  return p.status;
}

}  // namespace imc::replay::processes
