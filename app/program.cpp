#include "app/program.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "imc/version.h"

namespace imc::app {

void add_common_options(CLI::App& cli, CommonOptions& options) {
  cli.set_version_flag("--version", std::string("imc ") + IMC_VERSION_STRING);
  cli.add_option("--log-level", options.log_level,
                 "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  cli.add_option("--config", options.config_path,
                 "room configuration (TOML); default: the bundled local simulation");
}

bool init_logging(const CommonOptions& options) {
  const auto level = spdlog::level::from_str(options.log_level);
  if (level == spdlog::level::off && options.log_level != "off") {
    std::fprintf(stderr, "--log-level: unknown level '%s'\n", options.log_level.c_str());
    return false;
  }
  auto logger = spdlog::stderr_color_mt("imc");
  spdlog::set_default_logger(logger);
  spdlog::set_level(level);
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  return true;
}

std::string default_config_path() {
  return IMC_DEFAULT_CONFIG;
}

std::optional<config::Config> load_config_or_report(const CommonOptions& options) {
  const std::string path =
      options.config_path.empty() ? default_config_path() : options.config_path;
  auto result = config::load_file(path);
  if (!result.ok()) {
    std::fprintf(stderr, "config: %s\n", result.error().message().c_str());
    return std::nullopt;
  }
  return std::move(result.value());
}

}  // namespace imc::app
