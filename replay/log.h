// How imc-replay's subcommands report: their exit statuses, and plain stderr logging,
// since imc-replay must build without spdlog (the mingw-w64 core-only build of the
// determinism matrix has no imc_app). Levels as spdlog names them, so --log-level
// takes the same values as every other program. Single-threaded.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace imc::replay {

// The process exit status of a subcommand: 0 success, 1 a check failed (hash mismatch,
// divergence), 2 usage or I/O error, 3 a damaged input file.
inline constexpr int kExitOk = 0;
inline constexpr int kExitMismatch = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitDamaged = 3;

enum class Level { trace, debug, info, warn, error, critical, off };

inline Level& log_level() {
  static Level level = Level::info;
  return level;
}

inline bool set_log_level(std::string_view name) {
  static constexpr std::string_view kNames[] = {"trace", "debug",    "info", "warn",
                                                "error", "critical", "off"};
  for (int i = 0; i < 7; ++i) {
    if (name == kNames[i]) {
      log_level() = static_cast<Level>(i);
      return true;
    }
  }
  return false;
}

inline void log(Level level, const std::string& text) {
  static constexpr const char* kTags[] = {"trace", "debug",    "info", "warning",
                                          "error", "critical", ""};
  if (level < log_level() || level == Level::off) return;
  std::fprintf(stderr, "[imc-replay] [%s] %s\n", kTags[static_cast<int>(level)], text.c_str());
}

}  // namespace imc::replay
