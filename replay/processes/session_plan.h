// The command lines of a --processes run: imc-tracksim serving the capture in
// lockstep, imc-master in lockstep waiting for N replicas (with the capture's rate,
// session start and operator events), and N headless imc-replica, replica i on screen
// i / 2 of the room and eye i % 2. Pure.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"

namespace imc::replay::processes {

// Test-only "I:ARG" items (--replica-arg): ARG added to replica I's command line, I
// below `replicas`; the error names the item.
using ReplicaArgs = std::vector<std::pair<std::uint32_t, std::string>>;
[[nodiscard]] base::Result<ReplicaArgs> parse_replica_args(const std::vector<std::string>& items,
                                                           std::uint32_t replicas);

struct SessionPlan {
  std::string bin_dir;       // where imc-tracksim, imc-master and imc-replica are
  std::string capture_file;  // the capture the tracking server and the master read
  std::string command_log;   // where the master writes its command log
  std::uint32_t replicas = 8;
  std::uint32_t rate_hz = 50;
  std::string session_start;         // YYYY-MM-DDTHH:MM:SSZ
  std::vector<std::string> screens;  // the room's screen names; empty: the DAVE's four
  std::vector<std::string> config;   // "--config FILE", after each program's path
  ReplicaArgs replica_args;
};

[[nodiscard]] std::vector<std::string> tracksim_argv(const SessionPlan& p);
[[nodiscard]] std::vector<std::string> master_argv(const SessionPlan& p,
                                                   std::uint16_t tracking_port);
[[nodiscard]] std::vector<std::string> replica_argv(const SessionPlan& p, std::uint32_t index,
                                                    std::uint16_t master_port);

}  // namespace imc::replay::processes
