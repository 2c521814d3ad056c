#include "app/program.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__linux__) && defined(__GLIBC__)
#include <unistd.h>
#endif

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

void prefer_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (std::getenv("IMC_NO_HUGE_PAGES") != nullptr) return;
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb") != nullptr) return;
  std::string value = "glibc.malloc.hugetlb=1";
  if (tunables != nullptr && *tunables != '\0') value = std::string(tunables) + ":" + value;
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure: go on as we are
#else
  (void)argv;
#endif
}

}  // namespace imc::app
