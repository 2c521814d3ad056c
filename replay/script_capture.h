// Records a capture from an imc-tracksim motion script without sockets: the reply the
// simulator would send at every tick of the tracking rate (or a timeout where the
// script drops the reply), exactly as the master would receive them. This is how the
// bundled captures are made reproducibly (captures/README.md). Pure, single-threaded;
// not on the replicated path.
#pragma once

#include <cstdint>

#include "record/capture.h"
#include "tracksim/script.h"

namespace imc::replay {

// Ticks i = 0 .. floor(seconds * rate) - 1 at t = i / rate; event time_us = i * 10^6 / rate.
// Fails when the script yields a frame the tracking writer refuses.
[[nodiscard]] base::Result<record::Capture> capture_from_script(
    const tracksim::TrackSimScript& script, record::CaptureInfo info, double seconds);

}  // namespace imc::replay
