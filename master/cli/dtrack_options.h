// imc-master's DTrack input (docs/dtrack.md) from the configuration ([tracking] protocol,
// [tracking.dtrack]) and --dtrack [HOST:]PORT: which tracking input the session reads.
// Program code (master/cli), used by live_options (master_flags.h).
#pragma once

#include <string>

#include "base/error.h"
#include "config/config.h"
#include "master/net/live_master.h"

namespace imc::master::cli {

// The DAVE server or DTrack: sets options.dtrack (and rate_hz to DTrack's frame rate,
// unless --rate gave one) when `dtrack_flag` is given, or the configuration says
// protocol = "dtrack" and neither --tracking nor --lockstep asks for a tracking server
// (imc-replay run --processes replays a DTrack session's capture that way). An error
// (invalid_argument, naming the flag) on a malformed --dtrack, a fractional rate, or
// --dtrack with --tracking or --lockstep.
[[nodiscard]] base::Status choose_tracking_input(const config::Config& config,
                                                 const std::string& dtrack_flag,
                                                 bool tracking_flag_given, double rate_flag_hz,
                                                 net::LiveMasterOptions& options);

}  // namespace imc::master::cli
