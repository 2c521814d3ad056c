// The steady cursor on recorded tremor (issue 15). The bundled captures carry the
// tracksim scripts' wand tremor (2 mm) and tracking noise (1.5 mm); the same script
// without its noise and dropout lines gives where the hand really is, so
//   recorded tremor = the capture's wand position - the noiseless script's.
//   BM_WandJitter/<capture>: jitter at rest, the RMS of (wand - true hand) over the
//     frames where the true hand has been still for at least 1 s (under 1 mm/s), raw
//     and through the [input] One Euro filter (the values of config/default.toml);
//   BM_Tremor/0: the recorded tremor of three captures on a hand at rest: the jitter
//     (RMS deviation from the hand) raw and filtered;
//   BM_Tremor/1: the same tremor on a hand moving at 1 m/s: the steady-state lag
//     (after 1 s), with the tremor and on a clean ramp.
// Run from the repository root (or IMC_CAPTURE_DIR=captures):
//   imc-bench-master_cursor --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "master/pose_filter.h"
#include "protocol/tracking.h"
#include "record/capture.h"
#include "record/file_io.h"
#include "tracksim/script.h"

using namespace imc;

namespace {

struct Sample {
  std::uint64_t t_us = 0;
  master::InputFrame frame;
};

std::string dir() {
  const char* d = std::getenv("IMC_CAPTURE_DIR");
  return d && *d ? d : "captures";
}

std::vector<Sample> frames(const std::string& name) {
  auto bytes = record::read_file(dir() + "/" + name + ".capture");
  if (!bytes) return {};
  const record::Capture c = record::read_capture(bytes.value()).capture;
  std::vector<Sample> out;
  master::InputAssembler a;
  for (const record::InputEvent& e : c.events) {
    if (e.kind != record::EventKind::tracking_reply) continue;
    const auto parsed = protocol::parse_reply(e.reply);
    if (!parsed.ok()) continue;
    out.push_back({e.time_us, a.from_tracking(parsed.value(), e.time_us)});
  }
  return out;
}

// Where the hand really is at each capture frame: the capture's script without noise.
std::vector<master::DVec3> true_wand(const std::string& name, const std::vector<Sample>& s) {
  auto text = record::read_file(dir() + "/" + name + ".track");
  if (!text) return {};
  std::string clean;
  std::string line;
  for (std::uint8_t c : text.value()) {
    line.push_back(static_cast<char>(c));
    if (c != '\n') continue;
    if (line.rfind("noise", 0) != 0 && line.rfind("drop", 0) != 0) clean += line;
    line.clear();
  }
  auto script = tracksim::TrackSimScript::parse(clean, name);
  if (!script) return {};
  std::vector<master::DVec3> out;
  for (const Sample& x : s) {
    const auto f = script->sample(static_cast<double>(x.t_us) * 1e-6).frame;
    out.push_back(f.joystick ? f.joystick->position : master::DVec3{});
  }
  return out;
}

// Frames where the true hand has moved under 1 mm/s for the last 50 frames (1 s) and
// the wand is tracked.
std::vector<std::size_t> at_rest(const std::vector<Sample>& s,
                                 const std::vector<master::DVec3>& truth) {
  std::vector<std::size_t> out;
  std::size_t still = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    double d2 = 0.0;
    for (int d = 0; d < 3; ++d)
      d2 += (truth[i][d] - truth[i - 1][d]) * (truth[i][d] - truth[i - 1][d]);
    const double dt = static_cast<double>(s[i].t_us - s[i - 1].t_us) * 1e-6;
    still = d2 <= (1e-3 * dt) * (1e-3 * dt) ? still + 1 : 0;
    if (still >= 50 && s[i].frame.joystick_tracked) out.push_back(i);
  }
  return out;
}

template <class Get>
double deviation(const std::vector<std::size_t>& frames, const std::vector<master::DVec3>& truth,
                 Get get) {
  double sum = 0.0;
  for (std::size_t k : frames)
    for (int d = 0; d < 3; ++d) sum += (get(k)[d] - truth[k][d]) * (get(k)[d] - truth[k][d]);
  return frames.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(frames.size()));
}

// The [input] defaults of config/default.toml, or IMC_INPUT_FILTER="min_cutoff_hz,
// beta_s_per_m,d_cutoff_hz,speed_floor_m_per_s" to try others.
master::PoseFilterOptions filter_on() {
  master::PoseFilterOptions o;
  o.enabled = true;
  if (const char* e = std::getenv("IMC_INPUT_FILTER")) {
    (void)std::sscanf(e, "%lf,%lf,%lf,%lf", &o.min_cutoff_hz, &o.beta_s_per_m, &o.d_cutoff_hz,
                      &o.speed_floor_m_per_s);
  }
  return o;
}

void BM_WandJitter(benchmark::State& state, const char* name) {
  const auto s = frames(name);
  const auto truth = true_wand(name, s);
  if (s.empty() || truth.size() != s.size()) return state.SkipWithError("cannot read the capture");
  const auto rest = at_rest(s, truth);
  std::vector<master::DVec3> filtered(s.size());
  for (auto _ : state) {
    master::PoseFilter f(filter_on());
    for (std::size_t i = 0; i < s.size(); ++i) filtered[i] = f.apply(s[i].frame).joystick.position;
    benchmark::DoNotOptimize(filtered.data());
  }
  const double raw =
      deviation(rest, truth, [&](std::size_t k) { return s[k].frame.joystick.position; });
  const double out = deviation(rest, truth, [&](std::size_t k) { return filtered[k]; });
  state.counters["rest_frames"] = static_cast<double>(rest.size());
  state.counters["raw_mm"] = raw * 1e3;
  state.counters["filtered_mm"] = out * 1e3;
  state.counters["reduction_x"] = out > 0 ? raw / out : 0.0;
  state.SetItemsProcessed(static_cast<std::int64_t>(s.size()) * state.iterations());
}

// The recorded tremor (and tracking noise) of three captures: wand - true hand, every
// tracked frame.
const std::vector<master::DVec3>& recorded_tremor() {
  static const std::vector<master::DVec3> tremor = [] {
    std::vector<master::DVec3> out;
    for (const char* name : {"landscape_paint", "blob_animal", "pipe_sketch"}) {
      const auto s = frames(name);
      const auto truth = true_wand(name, s);
      if (truth.size() != s.size()) continue;
      for (std::size_t k = 0; k < s.size(); ++k) {
        if (!s[k].frame.joystick_tracked) continue;
        const auto& p = s[k].frame.joystick.position;
        out.push_back({p[0] - truth[k][0], p[1] - truth[k][1], p[2] - truth[k][2]});
      }
    }
    return out;
  }();
  return tremor;
}

// A hand moving at `speed` m/s along x (0: at rest) carrying the recorded tremor, at
// 50 Hz, through the filter: after 1 s, the RMS deviation from the true hand of the
// raw and the filtered wand (jitter) and the mean lag along x (filtered behind true).
void BM_Tremor(benchmark::State& state) {
  const double speed = static_cast<double>(state.range(0));
  const auto& tremor = recorded_tremor();
  if (tremor.size() < 200) return state.SkipWithError("no recorded tremor");
  double raw2 = 0.0, out2 = 0.0, lag = 0.0, clean_lag = 0.0;
  std::size_t count = 0;
  for (auto _ : state) {
    master::PoseFilter noisy(filter_on()), clean(filter_on());
    raw2 = out2 = lag = clean_lag = 0.0;
    count = 0;
    for (std::size_t i = 0; i < tremor.size(); ++i) {
      const master::DVec3 hand{speed * static_cast<double>(i) * 0.02, 1.3, 0.0};
      master::InputFrame f;
      f.timestamp_us = (i + 1) * 20000;
      f.joystick_tracked = f.glasses_tracked = true;
      f.joystick.position = hand;
      const master::DVec3 c = clean.apply(f).joystick.position;
      for (int d = 0; d < 3; ++d) f.joystick.position[d] += tremor[i][d];
      const master::DVec3 o = noisy.apply(f).joystick.position;
      if (i < 50) continue;
      ++count;
      lag += hand[0] - o[0];
      clean_lag += hand[0] - c[0];
      for (int d = 0; d < 3; ++d) {
        raw2 += tremor[i][d] * tremor[i][d];
        out2 += (o[d] - hand[d]) * (o[d] - hand[d]);
      }
    }
  }
  const double n = static_cast<double>(count);
  state.counters["speed_m_per_s"] = speed;
  state.counters["frames"] = n;
  state.counters["raw_jitter_mm"] = std::sqrt(raw2 / n) * 1e3;
  state.counters["filtered_jitter_mm"] = std::sqrt(out2 / n) * 1e3;
  state.counters["reduction_x"] = std::sqrt(raw2 / out2);
  if (speed > 0.0) {
    state.counters["lag_ms"] = lag / n / speed * 1e3;
    state.counters["clean_lag_ms"] = clean_lag / n / speed * 1e3;
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_WandJitter, landscape_paint, "landscape_paint");
BENCHMARK_CAPTURE(BM_WandJitter, blob_animal, "blob_animal");
BENCHMARK_CAPTURE(BM_WandJitter, pipe_sketch, "pipe_sketch");
BENCHMARK_CAPTURE(BM_WandJitter, mixed_session, "mixed_session");
BENCHMARK_CAPTURE(BM_WandJitter, undo_session, "undo_session");
BENCHMARK(BM_Tremor)->Arg(0)->Arg(1);
BENCHMARK_MAIN();
