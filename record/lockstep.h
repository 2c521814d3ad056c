// A capture as the lockstep tracking stream that `imc-tracksim --capture` serves and
// `imc-master --lockstep` reads (imc-replay run --processes): one reply per tick that
// the capture has a well-formed reply for, the id set to that tick (capture time /
// tracking period), so the master stamps the frame with the capture's time. Joystick
// events become the joy0/joy1 markers of every later reply (a real joystick's buttons
// replace the markers from its first event on, as in MasterReplay), malformed replies
// and timeouts are left out (the master makes no frame of them). Feeding these replies
// to MasterReplay gives the very command log of the capture (tests/replay). Pure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"

#include "protocol/tracking.h"
#include "record/capture.h"

namespace imc::record {

struct LockstepReply {
  std::uint64_t tick = 0;         // time_us / period_us of the capture event
  protocol::TrackingFrame frame;  // id == tick
};

// The tracking period of a capture in microseconds (1e6 / rate, rounded), as the
// master's TrackingClient computes it; 0 when the rate is 0.
[[nodiscard]] std::uint64_t capture_period_us(const CaptureInfo& info);

// Fails (naming the event) on a reply whose time is not a whole number of periods or
// whose tick does not fit the 32-bit request id.
[[nodiscard]] base::Result<std::vector<LockstepReply>> lockstep_replies(const Capture& capture);

// The operator events of a capture (kinds 4 and 5) with where `imc-master --lockstep
// --operator-events` applies them: after its `after_frames`-th input frame (0: right
// after its start commands), i.e. after as many frames as the capture has replies of
// lockstep_replies() before the event. In capture order.
struct LockstepOperator {
  std::uint64_t after_frames = 0;
  InputEvent event;
};
[[nodiscard]] std::vector<LockstepOperator> lockstep_operators(const Capture& capture);

// The operator input of a capture file for `imc-master --lockstep --operator-events
// FILE`: its joystick prompt and its operator events. A file cut short gives the events
// of its intact chunks, with the damage in `damage` (as the replay reads it); the error
// names the file when it cannot be read or has no intact header.
struct OperatorInput {
  bool await_button = false;  // CaptureInfo::await_button
  CaptureInfo info;           // the whole header: the input settings (version 4) too
  std::vector<LockstepOperator> events;
  std::optional<base::Error> damage;
};
[[nodiscard]] base::Result<OperatorInput> read_operator_input(const std::string& path);

// The first reply at `tick` or later (replies sorted by tick); nullptr after the last.
[[nodiscard]] const LockstepReply* lockstep_reply_at_or_after(
    const std::vector<LockstepReply>& replies, std::uint64_t tick);

}  // namespace imc::record
