#include "tracksim/motion.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "tracksim/recording.h"
#include "tracksim/script.h"

namespace imc::tracksim {

base::Result<Motion> parse_motion(MotionKind kind, std::string_view text, std::string_view name) {
  if (kind == MotionKind::recording) {
    auto rec = TrackingRecording::parse(text, name);
    if (!rec) return std::move(rec).error();
    const double length_s = rec->duration_s();
    return Motion{[r = std::move(rec.value())](double t) { return r.sample(t); }, length_s};
  }
  auto script = TrackSimScript::parse(text, name);
  if (!script) return std::move(script).error();
  const double length_s = script->duration_s();
  return Motion{[s = std::move(script.value())](double t) { return s.sample(t); }, length_s};
}

protocol::SampleSource served_motion(protocol::SampleSource motion, double length_s,
                                     bool from_first_request, std::function<void()> on_end) {
  struct State {
    bool started = false;
    double t0 = 0.0;
    bool ended = false;
  };
  auto state = std::make_shared<State>();
  return [motion = std::move(motion), on_end = std::move(on_end), state, length_s,
          from_first_request](double t) {
    if (!state->started) {
      state->started = true;
      state->t0 = from_first_request ? t : 0.0;
    }
    const double local = t - state->t0;
    if (!state->ended && local >= length_s) {
      state->ended = true;
      if (on_end) on_end();
    }
    return motion(local);
  };
}

void dump_motion(const protocol::SampleSource& source, double rate_hz, double duration_s,
                 const std::function<void(std::string_view)>& write, std::uint64_t batch_ticks) {
  const auto ticks = static_cast<std::uint64_t>(std::floor(duration_s * rate_hz + 0.5));
  const std::uint64_t batch = std::max<std::uint64_t>(batch_ticks, 1);
  for (std::uint64_t first = 0; first < ticks; first += batch)
    write(dump_lines(source, rate_hz, first, std::min(batch, ticks - first)));
}

}  // namespace imc::tracksim
