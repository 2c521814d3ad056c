#include "replay/script_capture.h"

namespace imc::replay {

base::Result<record::Capture> capture_from_script(const tracksim::TrackSimScript& script,
                                                  record::CaptureInfo info, double seconds) {
  record::Capture capture;
  const std::uint32_t rate = info.tracking_rate_hz ? info.tracking_rate_hz : 50;
  info.tracking_rate_hz = rate;
  capture.info = std::move(info);
  const auto ticks = static_cast<std::uint64_t>(seconds * rate);
  capture.events.reserve(ticks);
  for (std::uint64_t i = 0; i < ticks; ++i) {
    record::InputEvent e;
    e.time_us = i * 1000000ull / rate;
    const protocol::SimSample s = script.sample(static_cast<double>(i) / rate);
    if (s.skip_reply) {
      e.kind = record::EventKind::tracking_timeout;
    } else {
      auto line = protocol::write_reply(s.frame);
      if (!line.ok()) return std::move(line).error().within("script tick " + std::to_string(i));
      e.reply = std::move(line.value());
    }
    capture.events.push_back(std::move(e));
  }
  return capture;
}

}  // namespace imc::replay
