#include "replay/processes/session_plan.h"

#include <cstdlib>
#include <filesystem>

namespace imc::replay::processes {

namespace {

std::vector<std::string> with_config(const SessionPlan& p, std::vector<std::string> argv) {
  argv.insert(argv.begin() + 1, p.config.begin(), p.config.end());
  return argv;
}

std::string program(const SessionPlan& p, const char* name) {
  return (std::filesystem::path(p.bin_dir) / name).string();
}

}  // namespace

base::Result<ReplicaArgs> parse_replica_args(const std::vector<std::string>& items,
                                             std::uint32_t replicas) {
  ReplicaArgs out;
  for (const std::string& a : items) {
    const auto colon = a.find(':');
    char* end = nullptr;
    const unsigned long i = colon == std::string::npos ? 0 : std::strtoul(a.c_str(), &end, 10);
    if (colon == std::string::npos || end != a.c_str() + colon || i >= replicas) {
      return base::Error{base::ErrorKind::invalid_argument,
                         "--replica-arg '" + a + "'",
                         {},
                         "expected I:ARG with I below --replicas " + std::to_string(replicas)};
    }
    out.emplace_back(static_cast<std::uint32_t>(i), a.substr(colon + 1));
  }
  return out;
}

std::vector<std::string> tracksim_argv(const SessionPlan& p) {
  return with_config(p, {program(p, "imc-tracksim"), "--bind", "127.0.0.1", "--port", "0",
                         "--capture", p.capture_file});
}

std::vector<std::string> master_argv(const SessionPlan& p, std::uint16_t tracking_port) {
  return with_config(
      p, {program(p, "imc-master"), "--headless", "--lockstep", "--wait-replicas",
          std::to_string(p.replicas), "--tracking", "127.0.0.1:" + std::to_string(tracking_port),
          "--listen", "127.0.0.1:0", "--no-sync", "--rate", std::to_string(p.rate_hz),
          "--session-start", p.session_start, "--stall-timeout-ms", "600000", "--command-log",
          p.command_log,
          // Its session folder beside the command log, not in the user's
          // state home (master/net/durable_session.h).
          "--session-dir", p.command_log + ".sessions", "--replica-queue-limit",
          std::to_string(1ull << 31), "--operator-events", p.capture_file});
}

std::vector<std::string> replica_argv(const SessionPlan& p, std::uint32_t index,
                                      std::uint16_t master_port) {
  static const std::vector<std::string> kDave{"front", "left", "right", "floor"};
  const std::vector<std::string>& screens = p.screens.empty() ? kDave : p.screens;
  std::vector<std::string> args{program(p, "imc-replica"),
                                "--headless",
                                "--master",
                                "127.0.0.1:" + std::to_string(master_port),
                                "--screen",
                                screens[(index / 2) % screens.size()],
                                "--eye",
                                index % 2 ? "right" : "left"};
  for (const auto& [r, arg] : p.replica_args) {
    if (r == index) args.push_back(arg);
  }
  return with_config(p, std::move(args));
}

}  // namespace imc::replay::processes
