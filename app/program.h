// Program scaffolding shared by every IMC executable: the common command-line
// options (--help, --version, --log-level, --config) and logging set-up.
// Only programs (*/cli/) link this; nothing on the replicated path does.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "config/config.h"

namespace imc::app {

struct CommonOptions {
  std::string config_path;         // empty: the bundled default (config/default.toml)
  std::string log_level = "info";  // trace, debug, info, warn, error, critical, off
};

// Adds --version (one version source: CMake's project version), --log-level and
// --config to `cli`; CLI11 supplies --help.
void add_common_options(CLI::App& cli, CommonOptions& options);

// Configures spdlog's default logger (stderr, level from the options). Returns false
// and prints the reason when the level name is unknown.
bool init_logging(const CommonOptions& options);

// Loads --config, or the bundled default when none was given. On error prints
// "config: <reason>" to stderr and returns nullopt.
std::optional<config::Config> load_config_or_report(const CommonOptions& options);

// Path of the bundled default configuration (installed next to the sources).
std::string default_config_path();

}  // namespace imc::app
