// Validation of a replicated command against a Scene before it is applied (DESIGN.md
// §5): the next sequence number, the master's pre-state hash and, for ACTION, the
// picked vertex (exists, same position bits, same degree); for INFO TEXTURE an inline
// image within protocol/command.h's bounds (a PNG, its IHDR). A Rejection lists every
// field that differed, expected (the command's / the replica's next seq) and found.
// Plain values, single-threaded; on the replicated path (reads the Scene only).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "protocol/command.h"

namespace imc::replica {

class Scene;

struct Rejection {
  std::uint64_t seq = 0;        // the rejected command's sequence number
  protocol::CommandId command;  // its header + subheader
  std::vector<protocol::Difference> differences;

  // "seq 1832 ACTION rejected: pre_state_hash expected 0x9f3a... found 0x11c0...;
  // vertex_degree expected 6 found 5"
  [[nodiscard]] std::string message() const;
  [[nodiscard]] protocol::DivergenceReport to_report() const;
  bool operator==(const Rejection&) const = default;
};

// nullopt when `command` may be applied to `scene` now.
[[nodiscard]] std::optional<Rejection> validate_command(const Scene& scene,
                                                        const protocol::Command& command);

}  // namespace imc::replica
