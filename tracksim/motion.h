// What imc-tracksim serves: a motion script or a recorded stream parsed into one sample
// source (time -> tracking frame), the served clock (time 0 at the start, or at the first
// request), and `--dump`'s tick-by-tick replies. Pure: the caller reads the files and
// owns the clock. The served clock keeps its start in shared state (copies of it share
// it); call it from one thread. Not on the replicated path.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "base/error.h"
#include "protocol/tracking.h"

namespace imc::tracksim {

enum class MotionKind { script, recording };

struct Motion {
  protocol::SampleSource source;
  double length_s = 0.0;  // the script's duration_s(), the recording's last time
};

// The text as a script (docs/tracksim_script.md) or a recording ('<t> <reply>' lines,
// the --dump format); the parser's errors ("<name>:<line>: ...").
[[nodiscard]] base::Result<Motion> parse_motion(MotionKind kind, std::string_view text,
                                                std::string_view name);

// The motion as served: time t of the server is the motion's t - t0, where t0 is 0, or
// with from_first_request the time of the first call (the master's first GET), so a
// master slow to start still gets the motion from its beginning. `on_end` (may be
// empty) is called once, when a time at or past length_s has been served.
[[nodiscard]] protocol::SampleSource served_motion(protocol::SampleSource motion, double length_s,
                                                   bool from_first_request,
                                                   std::function<void()> on_end);

// `imc-tracksim --dump`: the lines of dump_lines (script.h) for the ticks i / rate_hz,
// i = 0 .. round(duration_s * rate_hz) - 1, handed to `write` in batches of at most
// `batch_ticks` ticks (bounded memory for long dumps). The same bytes for any batch.
void dump_motion(const protocol::SampleSource& source, double rate_hz, double duration_s,
                 const std::function<void(std::string_view)>& write,
                 std::uint64_t batch_ticks = 1000);

}  // namespace imc::tracksim
