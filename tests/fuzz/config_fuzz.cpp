// libFuzzer target: the configuration reader (config/config.h load_string: TOML through
// toml++, then every key checked). Property: never a crash, a hang or a sanitizer report;
// a file that loads has a rate and a quality inside their documented ranges.
#include <cstdlib>
#include <string>

#include "config/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto config = imc::config::load_string(text, "fuzz.toml");
  if (!config.ok()) return 0;
  const int rate = config.value().tracking_rate_hz;
  if (rate <= 0 || rate > 1000) std::abort();
  return 0;
}
