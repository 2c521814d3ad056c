// ART DTrack's ASCII output (DTrack2 "Technical Appendix", DTRACK3 Programmer's Guide;
// docs/wire/dtrack.md): one UDP datagram per measurement frame, one line per kind
// ("fr", "ts", "6dcal", "6d", "6df2", "3d"; other kinds are ignored by name). The one
// header that both the parser (the master's DTrack input) and the writer (imc-tracksim
// --dtrack, the round-trip tests, the fuzz target) include. Pure functions over bytes:
// no I/O, no locale (std::from_chars / std::to_chars), no exceptions escaping.
// Not on the replicated path (the master turns frames into commands).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"

namespace imc::protocol {

using DtrackVec3 = std::array<double, 3>;
// A rotation matrix as DTrack sends it, b0..b8 column by column:
// R = [[b0 b3 b6] [b1 b4 b7] [b2 b5 b8]]; room = R * body + position.
using DtrackRotation = std::array<double, 9>;
inline constexpr DtrackRotation kDtrackIdentity = {1, 0, 0, 0, 1, 0, 0, 0, 1};

// One body of a `6d` line: [id qu][sx sy sz eta theta phi][b0 ... b8].
struct DtrackBody {
  std::uint32_t id = 0;  // 0-based, as in the output (DTrack's GUI counts from 1)
  double quality = 1.0;  // 0..1; -1: not tracked
  DtrackVec3 position_mm{0.0, 0.0, 0.0};
  // eta theta phi in degrees (R = Rx(eta) Ry(theta) Rz(phi)) when the line carries them.
  std::optional<DtrackVec3> angles_deg;
  DtrackRotation rotation = kDtrackIdentity;
  bool operator==(const DtrackBody&) const = default;
};

// One Flystick of a `6df2` line: [id qu nbt nct][sx sy sz][b0 ... b8][bt ... ct ...].
struct DtrackFlystick {
  std::uint32_t id = 0;
  double quality = 1.0;  // -1: the pose is not tracked (buttons and joystick still are)
  std::uint32_t button_count = 0;
  // ceil(button_count / 32) words; button i is bit (i % 32) of word i / 32.
  std::vector<std::uint32_t> button_words;
  DtrackVec3 position_mm{0.0, 0.0, 0.0};
  DtrackRotation rotation = kDtrackIdentity;
  std::vector<double> joystick;  // one value per controller axis, -1..1
  [[nodiscard]] bool button(std::uint32_t index) const;
  bool operator==(const DtrackFlystick&) const = default;
};

struct DtrackFlysticks {
  std::uint32_t calibrated = 0;  // the line's first number: Flysticks defined in DTrack
  std::vector<DtrackFlystick> sticks;
  bool operator==(const DtrackFlysticks&) const = default;
};

// One marker of a `3d` line: [id qu][sx sy sz].
struct DtrackMarker {
  std::uint32_t id = 0;
  double quality = 1.0;
  DtrackVec3 position_mm{0.0, 0.0, 0.0};
  bool operator==(const DtrackMarker&) const = default;
};

// One datagram's measurements. A line kind that was absent (or malformed and skipped)
// is nullopt; a line that lists nothing ("6d 0") is an empty list.
struct DtrackFrame {
  std::optional<std::uint32_t> frame_counter;        // fr
  std::optional<double> timestamp_s;                 // ts: seconds since 00:00 UTC
  std::optional<std::uint32_t> calibrated_bodies;    // 6dcal
  std::optional<std::vector<DtrackBody>> bodies;     // 6d: the tracked bodies
  std::optional<DtrackFlysticks> flysticks;          // 6df2
  std::optional<std::vector<DtrackMarker>> markers;  // 3d
  std::vector<std::string> ignored;  // the kinds of the other lines, in arrival order
  // The first body / Flystick with this id, or nullptr.
  [[nodiscard]] const DtrackBody* find_body(std::uint32_t id) const;
  [[nodiscard]] const DtrackFlystick* find_flystick(std::uint32_t id) const;
  bool operator==(const DtrackFrame&) const = default;
};

// Bounds on what the parser accepts, so that a hostile sender cannot make it allocate
// without bound.
struct DtrackLimits {
  std::size_t max_datagram_bytes = 65507;  // an IPv4 UDP payload
  std::uint32_t max_items = 256;           // bodies, Flysticks or markers in one line
  std::uint32_t max_buttons = 256;         // per Flystick
  std::uint32_t max_axes = 32;             // joystick axes per Flystick
  std::size_t max_kind_bytes = 32;         // a line kind's name
};

// A parsed datagram: the frame of its well-formed lines, and one error per malformed
// line, which was skipped whole (its kind stays nullopt). Each error's context names
// the line kind and the datagram's frame counter, its location is the byte offset in
// the datagram where the problem starts: "dtrack 6d line (frame 1832) at offset 57:
// expected ']' after the id and quality of body 1 of 2, got '3'".
struct DtrackDatagram {
  DtrackFrame frame;
  std::vector<base::Error> skipped_lines;
};

// Lines end in "\n" or "\r\n"; the last may lack it; NUL bytes at the end (senders
// that send C strings) and blank lines are skipped. Fails only for a datagram larger
// than max_datagram_bytes; every other problem is a skipped line.
base::Result<DtrackDatagram> parse_dtrack(std::string_view datagram,
                                          const DtrackLimits& limits = {});

// The datagram of `frame`: its lines in the order fr, ts, 6dcal, 6df2, 6d, 3d (each one
// only when present), each ended by "\r\n" as DTrack ends them; numbers in the shortest
// text that reads back to the same binary64, so parse_dtrack(write_dtrack(x)).frame == x
// for every frame without ignored lines. Fails (invalid_argument, context "dtrack
// writer") on a non-finite number or a Flystick whose button words or counts do not fit.
base::Result<std::string> write_dtrack(const DtrackFrame& frame);

}  // namespace imc::protocol
