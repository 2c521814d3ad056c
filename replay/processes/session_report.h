// The verdict of a --processes run and how it is printed: every program's final line
// against the in-process replay's, and the master's command log against the in-process
// log, command by command (the hashes cannot see what is not replicated state, e.g. a
// LOAD_MESH's name). Text lines or one JSON object. Pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "record/command_log.h"
#include "replay/processes/program_lines.h"

namespace imc::replay::processes {

struct LogCheck {
  bool same = false;
  std::string text;  // "identical (783 commands)", "differs first at seq 12 (...)", ...
};
[[nodiscard]] LogCheck compare_logs(const std::vector<record::LogEntry>& in_process,
                                    const record::CommandLogRead& from_master);

struct InstanceResult {
  std::string name;  // "imc-master", "replica0", ...
  int exit_code = 0;
  std::string exit_text;  // "exited with status 0"
  std::optional<FinalLine> final;
};

struct SessionResult {
  std::string capture_path;
  std::size_t events = 0;
  std::size_t commands = 0;
  std::uint32_t replicas = 0;
  double wall_s = 0.0;
  FinalLine reference;                    // the in-process replay's (or --expect-hash's)
  bool reference_given = false;           // --expect-hash
  std::vector<InstanceResult> instances;  // the master, then the replicas that started
  LogCheck log;                           // empty text when the session failed
  std::string failure;                    // empty: every program ran to its end
  // Instances whose final line equals the reference.
  [[nodiscard]] std::size_t same() const;
  // No failure, all 1 + replicas final lines equal the reference, the logs equal.
  [[nodiscard]] bool identical() const;
};

[[nodiscard]] std::string session_report_text(const SessionResult& r);
[[nodiscard]] std::string session_report_json(const SessionResult& r);

}  // namespace imc::replay::processes
