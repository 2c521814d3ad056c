#include "replay/dtrack_capture.h"

namespace imc::replay {

base::Result<DtrackCapture> capture_from_script_dtrack(
    const tracksim::TrackSimScript& script, record::CaptureInfo info, double seconds,
    const tracksim::DtrackStreamOptions& stream) {
  tracksim::DtrackStream out(stream);
  master::DtrackInputOptions in_options;
  in_options.mapping = out.options().mapping;
  in_options.frame_rate_hz = out.options().frame_rate_hz;
  master::DtrackInput in(in_options);
  DtrackCapture result;
  info.tracking_rate_hz = out.options().frame_rate_hz;
  result.capture.info = std::move(info);
  auto receive = [&](const std::vector<std::string>& datagrams) {
    for (const std::string& d : datagrams) {
      master::DtrackFeed fed = in.feed(d);
      if (!fed.input) continue;
      record::InputEvent e;
      e.time_us = fed.input->time_us;
      e.kind = record::EventKind::tracking_reply;
      e.reply = std::move(fed.input->line);
      result.capture.events.push_back(std::move(e));
    }
  };
  const auto ticks = static_cast<std::uint64_t>(seconds * out.options().frame_rate_hz);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    auto datagrams = out.tick(k, script.sample(out.time_of(k)));
    if (!datagrams.ok()) return std::move(datagrams).error();
    receive(datagrams.value());
  }
  receive(out.flush());
  result.sent = out.stats();
  result.received = in.stats();
  return result;
}

}  // namespace imc::replay
