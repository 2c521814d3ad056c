// The ASCII tracking protocol (DESIGN.md §6, docs/wire/tracking.md): request and
// reply lines, their parser and writer, and a streaming line splitter. The one header
// that both imc-tracksim (writer) and the master's tracking client (parser) include.
// Pure functions over bytes: no I/O, no locale (std::from_chars / std::to_chars), no
// exceptions escaping. Not on the replicated path (the master turns frames into commands).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"

namespace imc::protocol {

// A rejected line is a base::Error whose context is "tracking reply", "tracking request"
// or "tracking writer" and whose location, where the problem has one, is the 0-based
// byte offset within the line where it starts (docs/wire/tracking.md lists them).

// Metres and a unit quaternion, w first (room frame: origin at the floor centre,
// +y up, +x right, -z towards the front wall).
struct TrackedPose {
  std::array<double, 3> position{0.0, 0.0, 0.0};
  std::array<double, 4> rotation{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
  bool operator==(const TrackedPose&) const = default;
};

struct TrackedTarget {
  std::string name;
  TrackedPose pose;
  bool operator==(const TrackedTarget&) const = default;
};

struct TrackedMarker {
  std::string name;
  std::array<double, 3> position{0.0, 0.0, 0.0};
  bool operator==(const TrackedMarker&) const = default;
};

// The joystick emulation markers: joy0 [trigger,pull_out,cursor_up] and
// joy1 [push_in,cursor_down,0]. A marker that is absent reads as all released.
struct JoystickButtons {
  double trigger = 0.0;  // analog 0..1 (as sent; not clamped)
  bool pull_out = false;
  bool cursor_up = false;
  bool push_in = false;
  bool cursor_down = false;
  bool operator==(const JoystickButtons&) const = default;
};

// One reply. Standard names are lifted into their own fields; every other Target and
// MarkerPos (unknown to the master, "ignored") is kept in arrival order.
struct TrackingFrame {
  std::optional<std::uint32_t> id;
  std::optional<TrackedPose> glasses;      // Target glasses
  std::optional<TrackedPose> joystick;     // Target joystick
  std::optional<JoystickButtons> buttons;  // set when joy0 or joy1 was present
  std::vector<TrackedTarget> other_targets;
  std::vector<TrackedMarker> other_markers;
  bool operator==(const TrackingFrame&) const = default;
};

struct TrackingRequest {
  std::optional<std::uint32_t> id;
  bool operator==(const TrackingRequest&) const = default;
};

// Bounds on what a parser accepts, so that a hostile peer cannot make it allocate
// without bound. A line longer than max_line_bytes is rejected before it is parsed.
struct TrackingLimits {
  std::size_t max_line_bytes = 16384;
  std::size_t max_records = 256;
  std::size_t max_name_bytes = 64;
};

inline constexpr std::string_view kGlassesTarget = "glasses";
inline constexpr std::string_view kJoystickTarget = "joystick";
inline constexpr std::string_view kJoy0Marker = "joy0";
inline constexpr std::string_view kJoy1Marker = "joy1";

// `line` is one whole reply including its final '\n'. Checks the length field against
// the bytes that follow it, every record's syntax, and every number (finite decimal).
base::Result<TrackingFrame> parse_reply(std::string_view line, const TrackingLimits& limits = {});

// The reply line for `frame`, including the length field and the final '\n'. Fails
// (error value) on a name outside [A-Za-z0-9_]+ or a non-finite number.
base::Result<std::string> write_reply(const TrackingFrame& frame);

// "GET\n" or "GET <id>\n" (a '\r' before the '\n' is accepted).
base::Result<TrackingRequest> parse_request(std::string_view line);
std::string write_request(const TrackingRequest& request);

// Whether a reply answers the request that was sent: an id sent must come back
// unchanged, and a reply to a request without id must carry none. An error gives the
// reason (stale replies after a reconnect are dropped with it).
base::Status check_reply_id(const TrackingFrame& reply, std::optional<std::uint32_t> sent_id);

// What a tracking server answers at one instant (imc-tracksim's script, recording or
// keyboard; protocol/net/tracking_server.h serves it).
struct SimSample {
  TrackingFrame frame;      // no id: the server copies the request's id in
  bool skip_reply = false;  // a dropped reply: the request gets no answer
};

// Any motion source (script, recording): the sample at t seconds since the start.
using SampleSource = std::function<SimSample(double time_s)>;

// Splits a byte stream (chunks split anywhere) into lines ending in '\n'. Holds at most
// max_line_bytes of an unfinished line plus the last chunk fed. A line longer than the
// limit is dropped up to its '\n' and reported once as overlong.
class LineReader {
 public:
  enum class Status { none, line, overlong };

  explicit LineReader(std::size_t max_line_bytes = TrackingLimits{}.max_line_bytes);

  void feed(std::string_view bytes);
  // Next event: a complete line (including '\n') in `line`, an overlong line that was
  // dropped (reason in `line`), or none until more bytes are fed.
  Status next(std::string& line);

  std::uint64_t dropped_lines() const { return dropped_lines_; }
  std::uint64_t stream_offset() const { return consumed_; }

 private:
  std::size_t max_line_bytes_;
  std::string pending_;
  std::size_t start_ = 0;       // first unconsumed byte of pending_
  bool discarding_ = false;     // inside an overlong line, skipping to its '\n'
  std::uint64_t consumed_ = 0;  // stream bytes consumed before pending_[start_]
  std::uint64_t dropped_lines_ = 0;
};

}  // namespace imc::protocol
