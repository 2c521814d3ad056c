// What the programs of a --processes run print on stdout that the run reads: the
// "listening on HOST:PORT" line (imc-tracksim, imc-master) and the "final seq=N
// hash=0x..." line every program prints at exit. Pure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace imc::replay::processes {

// The port of the first complete "listening on HOST:PORT" line; nullopt before it.
[[nodiscard]] std::optional<std::uint16_t> listening_port(const std::string& out);

struct FinalLine {
  std::uint64_t seq = 0;
  std::uint64_t hash = 0;
  bool operator==(const FinalLine&) const = default;
};
// The last "final seq=N hash=0x..." line (at the start of a line); nullopt without one.
[[nodiscard]] std::optional<FinalLine> final_line(const std::string& out);

}  // namespace imc::replay::processes
