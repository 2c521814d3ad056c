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

#include "protocol/tracking.h"
#include "tracksim/script.h"

namespace imc::tracksim {

struct RecordingLimits {
  std::size_t max_bytes = 64u << 20;
  std::size_t max_entries = 500000;  // about 2.8 hours at 50 Hz
};

struct RecordingResult;

class TrackingRecording {
 public:
  static RecordingResult parse(std::string_view text, std::string_view source_name,
                               const RecordingLimits& limits = {});

  protocol::SimSample sample(double time_s) const;
  std::size_t size() const { return times_.size(); }
  double duration_s() const { return times_.empty() ? 0.0 : times_.back(); }

 private:
  TrackingRecording() = default;
  std::vector<double> times_;
  std::vector<protocol::TrackingFrame> frames_;  // ids removed: the server copies the request's in
};

struct RecordingResult {
  std::optional<TrackingRecording> value;
  std::string error;  // "<source>:<line>: <reason>"
  bool ok() const { return value.has_value(); }
};

}  // namespace imc::tracksim
