#include "master/cli/dtrack_options.h"

#include <cmath>

namespace imc::master::cli {
namespace {

protocol::DtrackMapping mapping_of(const config::DtrackConfig& c) {
  protocol::DtrackMapping m;
  m.rotation = c.rotation;
  m.translation_m = c.translation_m;
  m.head_body = c.head_body;
  m.wand_flystick = c.wand_flystick;
  m.buttons = {c.buttons.trigger, c.buttons.pull_out, c.buttons.cursor_up, c.buttons.push_in,
               c.buttons.cursor_down};
  m.cursor_axis = c.cursor_axis;
  return m;
}

}  // namespace

std::optional<std::string> choose_tracking_input(const config::Config& config,
                                                 const std::string& dtrack_flag,
                                                 bool tracking_flag_given, double rate_flag_hz,
                                                 net::LiveMasterOptions& options) {
  // An explicit --tracking (or --lockstep, which reads a tracking server) outweighs the
  // configuration's protocol; --dtrack outweighs it too.
  if (dtrack_flag.empty() && (tracking_flag_given || options.lockstep ||
                              config.tracking_protocol != config::TrackingProtocol::dtrack))
    return std::nullopt;
  if (tracking_flag_given) return "--tracking and --dtrack: give one tracking input";
  if (options.lockstep) return "--lockstep: reads the thesis protocol's server, not DTrack";
  const config::DtrackConfig& c = config.dtrack;
  net::DtrackReceiverOptions d;
  d.address = c.listen.host;
  d.port = c.listen.port;
  d.multicast = c.multicast;
  d.multicast_interface = c.multicast_interface;
  if (!dtrack_flag.empty()) {
    const auto e = config::parse_port_or_endpoint(dtrack_flag, c.listen.host);
    if (!e) return "--dtrack: expected [HOST:]PORT, got '" + dtrack_flag + "'";
    d.address = e->host;
    d.port = e->port;
    // HOST a group: join it; another HOST: a local address, unicast. PORT alone keeps
    // the configuration's group.
    if (dtrack_flag.find(':') != std::string::npos)
      d.multicast = config::is_multicast_address(e->host) ? e->host : std::string();
  }
  // Joined and bound to the group itself: only the group's datagrams arrive.
  if (!d.multicast.empty()) d.address = d.multicast;
  const double rate = rate_flag_hz > 0.0 ? rate_flag_hz : static_cast<double>(c.frame_rate_hz);
  if (rate != std::floor(rate)) {
    return "--rate: DTrack's frame rate must be whole Hz (the capture's tracking period), got " +
           std::to_string(rate);
  }
  d.input.frame_rate_hz = static_cast<std::uint32_t>(rate);
  d.input.mapping = mapping_of(c);
  options.rate_hz = rate;
  options.dtrack = d;
  return std::nullopt;
}

std::string tracking_input_address(const net::LiveMasterOptions& o) {
  if (o.dtrack) return o.dtrack->address + ":" + std::to_string(o.dtrack->port);
  return o.tracking_host + ":" + std::to_string(o.tracking_port);
}

std::string tracking_input_text(const net::LiveMasterOptions& o) {
  return (o.dtrack ? "--dtrack " : "--tracking ") + tracking_input_address(o);
}

std::string dtrack_json_members(const net::LiveMasterOptions& options,
                                const net::LiveMasterResult& result) {
  if (!options.dtrack) return {};
  const auto& s = result.dtrack.input;
  auto member = [](const char* name, std::uint64_t v) {
    return std::string(",\"") + name + "\":" + std::to_string(v);
  };
  return member("dtrack_datagrams", s.datagrams) + member("dtrack_frames", s.frames) +
         member("dtrack_lost", s.lost) + member("dtrack_late", s.late) +
         member("dtrack_duplicates", s.duplicates) +
         member("dtrack_malformed_lines", s.malformed_lines) + member("dtrack_refused", s.refused) +
         member("dtrack_no_frame_counter", s.no_frame_counter) +
         member("dtrack_restarts", s.restarts) + member("dtrack_head_untracked", s.head_untracked) +
         member("dtrack_wand_untracked", s.wand_untracked) +
         member("dtrack_bad_rotation", s.bad_rotation) +
         member("dtrack_before_start", result.dtrack.before_start);
}

}  // namespace imc::master::cli
