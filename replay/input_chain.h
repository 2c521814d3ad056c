// The input side of a capture as a hash chain: each event parsed as the master parses
// it (protocol::parse_reply; malformed replies are dropped and counted) and hashed
// with the previous link, so two builds that parse any number differently disagree at
// that event. Used by `imc-replay chain --input` and the determinism matrix for the
// part of the pipeline before the master. Pure, single-threaded.
#pragma once

#include <cstdint>
#include <vector>

#include "record/capture.h"

namespace imc::replay {

struct InputLink {
  std::uint64_t index = 0;  // event index in the capture
  std::uint64_t time_us = 0;
  std::uint64_t hash = 0;  // XXH3-64 of the parsed event, seeded with the previous link
  bool malformed = false;  // a reply the parser refused (hashes its error offset)
};

[[nodiscard]] std::vector<InputLink> input_chain(const record::Capture& capture);

}  // namespace imc::replay
