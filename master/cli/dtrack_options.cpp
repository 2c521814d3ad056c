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
  m.buttons = {c.buttons.trigger,     c.buttons.pull_out, c.buttons.cursor_up, c.buttons.push_in,
               c.buttons.cursor_down, c.buttons.undo,     c.buttons.redo};
  m.cursor_axis = c.cursor_axis;
  return m;
}

base::Error bad(const char* flag, std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, flag, {}, std::move(why)};
}

}  // namespace

base::Status choose_tracking_input(const config::Config& config, const std::string& dtrack_flag,
                                   bool tracking_flag_given, double rate_flag_hz,
                                   net::LiveMasterOptions& options) {
  // An explicit --tracking (or --lockstep, which reads a tracking server) outweighs the
  // configuration's protocol; --dtrack outweighs it too.
  if (dtrack_flag.empty() && (tracking_flag_given || options.lockstep ||
                              config.tracking_protocol != config::TrackingProtocol::dtrack))
    return base::Ok{};
  if (tracking_flag_given) return bad("--dtrack", "give either --tracking or --dtrack, not both");
  if (options.lockstep) return bad("--dtrack", "--lockstep reads a tracking server, not DTrack");
  const config::DtrackConfig& c = config.dtrack;
  net::DtrackReceiverOptions d;
  d.address = c.listen.host;
  d.port = c.listen.port;
  d.multicast = c.multicast;
  d.multicast_interface = c.multicast_interface;
  if (!dtrack_flag.empty()) {
    const auto e = config::parse_port_or_endpoint(dtrack_flag, c.listen.host);
    if (!e) return bad("--dtrack", "expected [HOST:]PORT, got '" + dtrack_flag + "'");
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
    return bad("--rate",
               "DTrack's frame rate must be whole Hz (the capture's tracking period), got " +
                   std::to_string(rate));
  }
  d.input.frame_rate_hz = static_cast<std::uint32_t>(rate);
  d.input.mapping = mapping_of(c);
  options.rate_hz = rate;
  options.dtrack = d;
  return base::Ok{};
}

}  // namespace imc::master::cli
