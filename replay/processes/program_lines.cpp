#include "replay/processes/program_lines.h"

#include <cstdlib>

namespace imc::replay::processes {

std::optional<std::uint16_t> listening_port(const std::string& out) {
  const auto at = out.find("listening on ");
  if (at == std::string::npos) return std::nullopt;
  const auto eol = out.find('\n', at);
  if (eol == std::string::npos) return std::nullopt;
  const auto colon = out.rfind(':', eol);
  if (colon == std::string::npos || colon < at) return std::nullopt;
  const long port = std::strtol(out.substr(colon + 1, eol - colon - 1).c_str(), nullptr, 10);
  if (port <= 0 || port > 65535) return std::nullopt;
  return static_cast<std::uint16_t>(port);
}

std::optional<FinalLine> final_line(const std::string& out) {
  std::size_t at = out.rfind("final seq=");
  if (at == std::string::npos || (at > 0 && out[at - 1] != '\n')) return std::nullopt;
  FinalLine f;
  char* end = nullptr;
  f.seq = std::strtoull(out.c_str() + at + 10, &end, 10);
  const std::string rest(end);
  if (rest.rfind(" hash=0x", 0) != 0) return std::nullopt;
  f.hash = std::strtoull(rest.c_str() + 8, &end, 16);
  return f;
}

}  // namespace imc::replay::processes
