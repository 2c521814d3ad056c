// DtrackInput: ART DTrack datagrams in the order they arrive -> the master's tracking
// input (docs/dtrack.md). Each datagram is parsed (protocol/dtrack.h), ordered by its
// frame counter (an older or equal frame is dropped and counted: late, reordered or
// duplicated; skipped counters are counted as lost), mapped onto the room and IMC's
// tools (protocol/dtrack_room.h), and handed on as the very tracking frame and reply
// line that the thesis protocol's parser gives, stamped with the frame's own time
// ((frame - first frame) x the DTrack frame period), so the capture records it as any
// tracking reply and every replay (imc-replay run, verify, fuzz, --processes) reads it
// unchanged. Targets that are not tracked are left out: the InputAssembler holds their
// last pose; the wand's buttons are held while its Flystick is missing from a datagram.
// No sockets (master/net/dtrack_receiver.h feeds it); single-threaded; deterministic.
// Not on the replicated path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "protocol/dtrack.h"
#include "protocol/dtrack_room.h"
#include "protocol/tracking.h"
#include "room/tool_shelf.h"

namespace imc::master {

struct DtrackInputOptions {
  protocol::DtrackMapping mapping;
  std::uint32_t frame_rate_hz = 60;  // DTrack's measurement rate: one frame counter step
  // A frame counter this many frames or more behind the last one (or 300 times as far
  // ahead), followed by a frame that continues from it, is taken as a restart of
  // DTrack (the time goes on by one period), not as late datagrams; 0: two seconds of
  // frames.
  std::uint32_t restart_frames = 0;
  protocol::DtrackLimits limits;
};

struct DtrackInputStats {
  std::uint64_t datagrams = 0;         // fed
  std::uint64_t frames = 0;            // handed on
  std::uint64_t refused = 0;           // refused whole (too large, or not representable)
  std::uint64_t malformed_lines = 0;   // lines skipped (the rest of the datagram counts)
  std::uint64_t no_frame_counter = 0;  // without a readable fr line: dropped
  std::uint64_t duplicates = 0;        // the last frame handed on again: dropped
  std::uint64_t late = 0;              // an older frame (late or reordered): dropped
  std::uint64_t lost = 0;              // frame counters never handed on between two that were
  std::uint64_t restarts = 0;          // counter jumps taken as a DTrack restart (time goes on)
  std::uint64_t head_untracked = 0;    // frames handed on without the head
  std::uint64_t wand_untracked = 0;    // frames handed on without the wand's pose
  std::uint64_t bad_rotation = 0;      // frames with a head or wand matrix that is no rotation
  bool operator==(const DtrackInputStats&) const = default;
};

enum class DtrackVerdict : std::uint8_t { accepted, refused, no_frame_counter, duplicate, late };
[[nodiscard]] const char* verdict_name(DtrackVerdict v);

// An accepted datagram as the master's tracking input.
struct DtrackInputFrame {
  std::uint64_t time_us = 0;  // (frame - first frame) x period: the InputFrame's and capture's time
  std::uint32_t frame_counter = 0;
  protocol::TrackingFrame frame;  // room frame, metres, no id
  std::string line;               // write_reply(frame): what the capture records
  // The undo / redo buttons pressed in this frame (down now, up in the last frame that
  // had the wand's Flystick), in that order: tool uses the master records as operator
  // inputs after the frame (imc-master), as a joystick's [joystick] undo button is.
  std::vector<room::ToolId> tools;
};

struct DtrackFeed {
  DtrackVerdict verdict = DtrackVerdict::accepted;
  std::optional<std::uint32_t> frame_counter;  // the datagram's, when it has one
  std::optional<DtrackInputFrame> input;       // when accepted
  // The skipped lines' errors and, for a refused datagram, the reason.
  std::vector<base::Error> problems;
};

class DtrackInput {
 public:
  explicit DtrackInput(DtrackInputOptions options);

  DtrackFeed feed(std::string_view datagram);

  [[nodiscard]] const DtrackInputStats& stats() const { return stats_; }
  // The DTrack frame period in microseconds (1e6 / rate, rounded, as the capture's
  // tracking period: record/lockstep.h capture_period_us).
  [[nodiscard]] std::uint64_t period_us() const { return period_us_; }

 private:
  DtrackInputOptions options_;
  std::uint64_t period_us_ = 16667;
  std::uint32_t restart_frames_ = 120;
  bool started_ = false;
  std::uint64_t first_ = 0;  // the unwrapped counter of the first frame handed on
  std::uint64_t last_ = 0;   // ... and of the last one
  std::uint32_t last_raw_ = 0;
  std::optional<std::uint32_t> restart_candidate_;    // a far jump, until a frame follows it
  std::optional<protocol::JoystickButtons> buttons_;  // the wand's, held
  protocol::DtrackEditButtons edit_held_;             // the wand's undo / redo, held
  DtrackInputStats stats_;
};

}  // namespace imc::master
