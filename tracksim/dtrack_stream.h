// imc-tracksim's DTrack output (docs/dtrack.md): the motion (a script, a recording) as
// the datagrams an ART DTrack system would send, one per frame at the frame rate: fr
// (first_frame + tick), ts (the tick's time), 6dcal, the wand Flystick and the head
// body mapped into DTrack's frame with the inverse of the configured room transform
// (protocol/dtrack_room.h), written by protocol/dtrack.h. A dropped reply of the script
// is a lost datagram; seeded faults duplicate datagrams or hold one back behind the
// next (reordering), so the master's handling of both can be exercised end to end.
// Pure and deterministic (base/rng.h); no sockets (tracksim/net/dtrack_sender.h sends
// it, imc-replay record-script --dtrack feeds it to the master in-process). Not on the
// replicated path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/rng.h"
#include "protocol/dtrack_room.h"
#include "protocol/tracking.h"

namespace imc::tracksim {

struct DtrackFaults {
  std::uint32_t duplicate_ppm = 0;  // a datagram sent twice, parts per million
  std::uint32_t reorder_ppm = 0;    // a datagram held back and sent after the next one
  std::uint64_t seed = 1;
};

struct DtrackStreamOptions {
  protocol::DtrackMapping mapping;
  std::uint32_t frame_rate_hz = 60;
  std::uint32_t first_frame = 0;  // the frame counter of tick 0 (wraps at 2^32)
  DtrackFaults faults;
};

struct DtrackStreamStats {
  std::uint64_t ticks = 0;
  std::uint64_t datagrams = 0;  // sent, duplicates included
  std::uint64_t dropped = 0;    // ticks whose reply the motion drops
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  bool operator==(const DtrackStreamStats&) const = default;
};

class DtrackStream {
 public:
  explicit DtrackStream(DtrackStreamOptions options);

  // The datagrams to send at tick `tick` (time tick / rate), whose motion sample is
  // `sample`: none (a dropped reply, or this one held back), one, or more (a duplicate,
  // or the one held back before). Fails on a frame the DTrack writer refuses.
  base::Result<std::vector<std::string>> tick(std::uint64_t tick,
                                              const protocol::SimSample& sample);
  // The datagram still held back at the end, if any.
  std::vector<std::string> flush();

  [[nodiscard]] double time_of(std::uint64_t tick) const {
    return static_cast<double>(tick) / options_.frame_rate_hz;
  }
  [[nodiscard]] const DtrackStreamStats& stats() const { return stats_; }
  [[nodiscard]] const DtrackStreamOptions& options() const { return options_; }

 private:
  DtrackStreamOptions options_;
  base::Rng rng_;
  std::optional<std::string> held_;
  DtrackStreamStats stats_;
};

}  // namespace imc::tracksim
