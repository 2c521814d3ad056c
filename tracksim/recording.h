// A recorded tracking stream for imc-tracksim to play back: one "<t> <reply line>" per
// line (seconds since the start, then a whole tracking reply), the format that
// `imc-tracksim --dump` prints. Parsing checks every reply; playback answers time t
// with the latest reply at or before t (the first before it starts, the last after it
// ends). Immutable after parsing; pure. Not on the replicated path.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "protocol/tracking.h"
#include "tracksim/script.h"

namespace imc::tracksim {

struct RecordingLimits {
  std::size_t max_bytes = 64u << 20;
  std::size_t max_entries = 500000;  // about 2.8 hours at 50 Hz
};

class TrackingRecording {
 public:
  // Errors name the source and the 1-based line ("r.rec:2: time 0.5 s comes before the
  // previous line's"; a reply's own error within it: "r.rec:4: tracking reply at offset
  // 0: ..."), or only the source for the whole text.
  static base::Result<TrackingRecording> parse(std::string_view text, std::string_view source_name,
                                               const RecordingLimits& limits = {});

  protocol::SimSample sample(double time_s) const;
  std::size_t size() const { return times_.size(); }
  double duration_s() const { return times_.empty() ? 0.0 : times_.back(); }

 private:
  TrackingRecording() = default;
  std::vector<double> times_;
  std::vector<protocol::TrackingFrame> frames_;  // ids removed: the server copies the request's in
};

}  // namespace imc::tracksim
