#include "tracksim/dtrack_stream.h"

#include <algorithm>

namespace imc::tracksim {

DtrackStream::DtrackStream(DtrackStreamOptions options)
    : options_(options), rng_(options.faults.seed) {
  options_.frame_rate_hz = std::clamp<std::uint32_t>(options_.frame_rate_hz, 1, 1000);
}

base::Result<std::vector<std::string>> DtrackStream::tick(std::uint64_t tick,
                                                          const protocol::SimSample& sample) {
  ++stats_.ticks;
  std::vector<std::string> out;
  // The fault draws happen every tick, so a seed gives the same faults whatever drops.
  const bool duplicate = rng_.chance_ppm(options_.faults.duplicate_ppm);
  const bool reorder = rng_.chance_ppm(options_.faults.reorder_ppm);
  if (sample.skip_reply) {
    ++stats_.dropped;
    return out;
  }
  const auto counter = static_cast<std::uint32_t>(options_.first_frame + tick);
  const protocol::DtrackFrame frame =
      protocol::tracking_to_dtrack(options_.mapping, sample.frame, counter, time_of(tick));
  auto text = protocol::write_dtrack(frame);
  if (!text.ok()) return std::move(text).error().within("dtrack tick " + std::to_string(tick));
  if (reorder && !held_) {
    held_ = std::move(text).value();
    ++stats_.reordered;
    return out;
  }
  out.push_back(text.value());
  if (duplicate) {
    out.push_back(text.value());
    ++stats_.duplicated;
  }
  if (held_) {
    out.push_back(std::move(*held_));
    held_.reset();
  }
  stats_.datagrams += out.size();
  return out;
}

std::vector<std::string> DtrackStream::flush() {
  std::vector<std::string> out;
  if (held_) {
    out.push_back(std::move(*held_));
    held_.reset();
    ++stats_.datagrams;
  }
  return out;
}

}  // namespace imc::tracksim
