#include "tracksim/cli/dtrack_run.h"

#include <cmath>

namespace imc::tracksim::cli {

void add_dtrack_options(CLI::App& cli, DtrackFlags& flags) {
  auto* group = cli.add_option_group("dtrack", "ART DTrack output (docs/dtrack.md)");
  auto* target = group->add_option(
      "--dtrack", flags.target,
      "send the motion as ART DTrack datagrams to UDP HOST:PORT (a host or a multicast "
      "group) at [tracking.dtrack] frame_rate_hz (or --rate), instead of serving TCP");
  for (const char* other :
       {"--dump", "--window", "--capture", "--port", "--bind", "--from-first-request"}) {
    target->excludes(cli.get_option(other));
  }
  group
      ->add_option("--dtrack-duplicate", flags.duplicate_ppm,
                   "with --dtrack: send this many datagrams per million twice")
      ->check(CLI::Range(0, 1000000))
      ->needs(target);
  group
      ->add_option("--dtrack-reorder", flags.reorder_ppm,
                   "with --dtrack: hold this many datagrams per million back behind the next")
      ->check(CLI::Range(0, 1000000))
      ->needs(target);
  group->add_option("--dtrack-seed", flags.seed, "with --dtrack: the seed of those faults")
      ->needs(target);
  group
      ->add_option("--dtrack-first-frame", flags.first_frame,
                   "with --dtrack: the frame counter of the first datagram (default 0)")
      ->needs(target);
}

base::Result<net::DtrackServeOptions> dtrack_serve_options(const DtrackFlags& flags,
                                                           const config::Config& config,
                                                           double rate_hz, double exit_after_s) {
  const auto target = config::parse_endpoint(flags.target);
  if (!target) {
    return base::Error{base::ErrorKind::invalid_argument,
                       "--dtrack",
                       {},
                       "expected HOST:PORT, got '" + flags.target + "'"};
  }
  const config::DtrackConfig& c = config.dtrack;
  const double rate = rate_hz > 0.0 ? rate_hz : c.frame_rate_hz;
  if (rate != std::floor(rate) || rate < 1.0 || rate > 1000.0) {
    return base::Error{base::ErrorKind::invalid_argument,
                       "--rate",
                       {},
                       "DTrack's frame rate must be whole Hz 1..1000, got " + std::to_string(rate)};
  }
  net::DtrackServeOptions o;
  o.host = target->host;
  o.port = target->port;
  o.exit_after_s = exit_after_s;
  o.stream.frame_rate_hz = static_cast<std::uint32_t>(rate);
  o.stream.first_frame = flags.first_frame;
  o.stream.faults = {flags.duplicate_ppm, flags.reorder_ppm, flags.seed};
  o.stream.mapping.rotation = c.rotation;
  o.stream.mapping.translation_m = c.translation_m;
  o.stream.mapping.head_body = c.head_body;
  o.stream.mapping.wand_flystick = c.wand_flystick;
  o.stream.mapping.buttons = {c.buttons.trigger, c.buttons.pull_out, c.buttons.cursor_up,
                              c.buttons.push_in, c.buttons.cursor_down};
  o.stream.mapping.cursor_axis = c.cursor_axis;
  o.udp.multicast_interface = c.multicast_interface;
  return o;
}

}  // namespace imc::tracksim::cli
