// Records a capture from an imc-tracksim motion script through the DTrack path, without
// sockets: the script as the datagrams imc-tracksim --dtrack sends (tracksim::DtrackStream,
// faults included), fed in that order to the master's DTrack input (master::DtrackInput),
// each accepted frame a tracking reply event at its frame time, exactly what imc-master
// --dtrack --record writes. This is how the bundled DTrack capture is made reproducibly
// (captures/README.md). Pure, single-threaded; not on the replicated path.
#pragma once

#include "master/dtrack_input.h"
#include "record/capture.h"
#include "tracksim/dtrack_stream.h"
#include "tracksim/script.h"

namespace imc::replay {

struct DtrackCapture {
  record::Capture capture;
  tracksim::DtrackStreamStats sent;
  master::DtrackInputStats received;
};

// Ticks k = 0 .. floor(seconds * rate) - 1 of the stream's frame rate (the capture's
// tracking_rate_hz); the master's input uses the stream's mapping and rate. Fails when
// the stream refuses a frame.
[[nodiscard]] base::Result<DtrackCapture> capture_from_script_dtrack(
    const tracksim::TrackSimScript& script, record::CaptureInfo info, double seconds,
    const tracksim::DtrackStreamOptions& stream);

}  // namespace imc::replay
