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

// For programs that build large meshes (imc-mesh): on Linux with glibc, re-executes the
// program once with GLIBC_TUNABLES=glibc.malloc.hugetlb=1, so malloc backs its large
// blocks with transparent huge pages. On this project's VMs a first touch of a 4 KiB
// page costs about 13 us: importing a 200k-face PLY took 15,600 page faults and 330 ms
// of CPU, with huge pages 3,300 faults and 185 ms (bench/mesh_io_bench.cpp, README
// "Performance"). Returns (does nothing) when the tunable is already set, when
// IMC_NO_HUGE_PAGES is set, elsewhere, or when the exec fails.
void prefer_huge_pages(char** argv);

}  // namespace imc::app
