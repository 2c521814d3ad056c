// imc-master's DTrack input (docs/dtrack.md) from the configuration ([tracking] protocol,
// [tracking.dtrack]) and --dtrack [HOST:]PORT: which input the session reads, the
// capture's source text, and the counters for --json. Program code (master/cli).
#pragma once

#include <optional>
#include <string>

#include "config/config.h"
#include "master/net/live_master.h"

namespace imc::master::cli {

// The DAVE server or DTrack: sets options.dtrack (and rate_hz to DTrack's frame rate,
// unless --rate gave one) when `dtrack_flag` is given, or the configuration says
// protocol = "dtrack" and neither --tracking nor --lockstep asks for a tracking server
// (imc-replay run --processes replays a DTrack session's capture that way). An error
// text (for "imc-master: <text>") on a malformed flag or --dtrack with --tracking or
// --lockstep.
[[nodiscard]] std::optional<std::string> choose_tracking_input(const config::Config& config,
                                                               const std::string& dtrack_flag,
                                                               bool tracking_flag_given,
                                                               double rate_flag_hz,
                                                               net::LiveMasterOptions& options);

// "--tracking HOST:PORT" or "--dtrack HOST:PORT": where the session's input came from.
[[nodiscard]] std::string tracking_input_text(const net::LiveMasterOptions& options);
// Its "HOST:PORT" alone (the capture's session name).
[[nodiscard]] std::string tracking_input_address(const net::LiveMasterOptions& options);

// The DTrack counters as JSON members (",\"dtrack_frames\":N,..."); "" without DTrack.
[[nodiscard]] std::string dtrack_json_members(const net::LiveMasterOptions& options,
                                              const net::LiveMasterResult& result);

}  // namespace imc::master::cli
