// imc-tracksim --dtrack HOST:PORT (docs/dtrack.md): its flags and their options for
// tracksim/net/serve.h serve_dtrack from the configuration ([tracking.dtrack]: the
// mapping, the frame rate, the multicast interface). Program code (tracksim/cli).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "base/error.h"
#include "config/config.h"
#include "tracksim/net/serve.h"

namespace imc::tracksim::cli {

struct DtrackFlags {
  std::string target;  // HOST:PORT; empty: no DTrack
  std::uint32_t duplicate_ppm = 0;
  std::uint32_t reorder_ppm = 0;
  std::uint64_t seed = 1;
  std::uint32_t first_frame = 0;
};

// --dtrack and its fault options; call after --dump, --window, --capture, --port, --bind
// and --from-first-request exist (it excludes them).
void add_dtrack_options(CLI::App& cli, DtrackFlags& flags);

// The sender's options: the target, the rate (`rate_hz` > 0, or [tracking.dtrack]
// frame_rate_hz; whole Hz), the configuration's mapping and multicast interface. An
// error (invalid_argument, naming the flag) on a malformed target or rate.
[[nodiscard]] base::Result<net::DtrackServeOptions> dtrack_serve_options(
    const DtrackFlags& flags, const config::Config& config, double rate_hz, double exit_after_s);

}  // namespace imc::tracksim::cli
