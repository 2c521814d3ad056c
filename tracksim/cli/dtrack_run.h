// imc-tracksim --dtrack HOST:PORT (docs/dtrack.md): its options, and the run that sends
// the motion as ART DTrack datagrams until SIGINT/SIGTERM or --exit-after. Program code
// (tracksim/cli); the sending is tracksim/net/dtrack_sender.h.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "config/config.h"
#include "protocol/tracking.h"

namespace imc::tracksim::cli {

struct DtrackFlags {
  std::string target;  // HOST:PORT; empty: no DTrack
  std::uint32_t duplicate_ppm = 0;
  std::uint32_t reorder_ppm = 0;
  std::uint64_t seed = 1;
  std::uint32_t first_frame = 0;
};

// --dtrack and its fault options (a group of their own); call after --dump, --window,
// --capture, --port, --bind and --from-first-request exist (it excludes them).
void add_dtrack_options(CLI::App& cli, DtrackFlags& flags);

// Sends `motion` (time 0 = the start) until a signal or `exit_after_s` (> 0); the rate
// is `rate_hz` (> 0) or the configuration's [tracking.dtrack] frame_rate_hz, the mapping
// the configuration's. Prints `imc-tracksim: dtrack to HOST:PORT` on stdout. Returns the
// exit code (2: a bad target or rate, 1: the socket did not open).
int run_dtrack(const DtrackFlags& flags, const config::Config& config,
               protocol::SampleSource motion, double length_s, double exit_after_s, double rate_hz);

}  // namespace imc::tracksim::cli
