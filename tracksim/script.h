// imc-tracksim's motion script (docs/tracksim_script.md): waypoints for the glasses
// and the joystick, button presses, the analog trigger, seeded noise and simulated
// dropouts, parsed from text and evaluated into tracking frames at any time.
// Immutable after parsing; sample() is a pure function of the time (no state, no
// clock, no libm transcendentals: only + - * / sqrt floor fmod), so a script gives
// the same replies bit for bit on every build. Not on the replicated path itself.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "protocol/tracking.h"

namespace imc::tracksim {

enum class Interpolation { linear, smooth };  // smooth: smoothstep in time, C1 at waypoints

struct Waypoint {
  double time_s = 0.0;
  protocol::TrackedPose pose;
  Interpolation arrive = Interpolation::linear;  // shapes the segment that ends here
};

struct ButtonEvent {
  double time_s = 0.0;
  int button = 0;  // 0 pull_out, 1 cursor_up, 2 push_in, 3 cursor_down
  bool pressed = false;
};

struct TriggerKey {
  double time_s = 0.0;
  double value = 0.0;  // 0..1, linear between keys
};

enum class DropTarget { glasses, joystick, reply };

struct Dropout {
  DropTarget what = DropTarget::glasses;
  double probability = 0.0;  // per sample, from the seeded hash of (seed, time)
};

struct HiddenSpan {
  DropTarget what = DropTarget::glasses;
  double from_s = 0.0;  // hidden in [from_s, to_s)
  double to_s = 0.0;
};

struct ScriptLimits {
  std::size_t max_bytes = 1u << 20;
  std::size_t max_entries = 100000;  // waypoints + events + keys
};

class TrackSimScript {
 public:
  // Errors name the source and the 1-based line ("t.track:3: unknown directive 'x' ..."),
  // or only the source for the whole text ("t.track: script of N bytes exceeds ...").
  static base::Result<TrackSimScript> parse(std::string_view text, std::string_view source_name,
                                            const ScriptLimits& limits = {});

  // The frame at `time_s` seconds since the start (>= 0). Before the first waypoint a
  // target holds its first pose, after the last its last pose (or time wraps with loop).
  protocol::SimSample sample(double time_s) const;

  // The latest time of any waypoint, event or key (the loop period when loop is set).
  double duration_s() const;

  const std::vector<Waypoint>& glasses() const { return glasses_; }
  const std::vector<Waypoint>& joystick() const { return joystick_; }

 private:
  friend class ScriptParser;
  TrackSimScript() = default;

  std::vector<Waypoint> glasses_;
  std::vector<Waypoint> joystick_;
  std::vector<ButtonEvent> buttons_;
  std::vector<TriggerKey> trigger_;
  std::vector<Dropout> dropouts_;
  std::vector<HiddenSpan> hidden_;
  std::uint64_t seed_ = 1;
  double tremor_mm_ = 0.0;
  double tracking_noise_mm_ = 0.0;
  double loop_s_ = 0.0;  // 0: no loop
};

// Yaw (about +y), pitch (about +x), roll (about +z) in degrees to a unit quaternion
// q = yaw * pitch * roll, computed with basic operations only (bit-identical everywhere).
std::array<double, 4> ypr_degrees_to_quaternion(double yaw_deg, double pitch_deg, double roll_deg);

// The lines `imc-tracksim --dump` prints: "<t> <reply>" for each tick i at t = i / rate_hz,
// i = first_tick .. first_tick+ticks-1; a tick whose reply is dropped prints nothing.
// Times and numbers in shortest round-trip fixed notation, so a dump replays exactly.
std::string dump_lines(const protocol::SampleSource& source, double rate_hz,
                       std::uint64_t first_tick, std::uint64_t ticks);
inline std::string dump_lines(const TrackSimScript& script, double rate_hz, std::uint64_t ticks) {
  return dump_lines([&script](double t) { return script.sample(t); }, rate_hz, 0, ticks);
}

}  // namespace imc::tracksim
