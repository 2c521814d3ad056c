// The steady cursor's input filter: a One Euro filter (Casiez, Roussel and Vogel, CHI
// 2012) on the tracked glasses and wand before they drive anything on the master.
// Chosen over a fixed low-pass or a Kalman filter because it needs no motion model and
// trades jitter for lag by speed: at rest its cutoff is min_cutoff_hz (tremor and
// tracking noise are removed), in motion the cutoff grows by beta per m/s of filtered
// speed above a tremor floor (the lag at 1 m/s stays under one 50 Hz tick). Its smoothing factor
// alpha = r / (1 + r), r = 2 pi fc dt, needs only + - * / and sqrt (base/det_math.h),
// so the same input stream gives the same bits on every build: the filter runs in
// MasterCore::on_input and its parameters are recorded in captures ([input] config,
// CaptureInfo version 4), so replays agree with the live session. Time comes only from
// the frames' timestamps. Plain values, single-threaded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "master/input_frame.h"

namespace imc::master {

struct PoseFilterOptions {
  bool enabled = false;  // off: frames pass unchanged (captures older than version 4)
  double min_cutoff_hz = 0.07;
  double beta_s_per_m = 15.0;  // cutoff increase per m/s (per rad/s for rotations)
  double d_cutoff_hz = 1.0;    // the speed estimate's own low-pass
  // Speeds up to this are tremor, not motion: the cutoff grows only with the speed
  // above it (a dead band on One Euro's speed term, so tremor does not open the filter).
  double speed_floor_m_per_s = 0.12;
  bool operator==(const PoseFilterOptions&) const = default;
};

// One Euro on an N-vector with one cutoff from the filtered speed's magnitude.
template <std::size_t N>
class OneEuro {
 public:
  using Vec = std::array<double, N>;
  explicit OneEuro(PoseFilterOptions o = {}) : o_(o) {}
  // The filtered value. The first sample, or one after a gap over kMaxGapS, is passed
  // through and (re)starts the filter; dt <= 0 keeps the last value.
  Vec filter(const Vec& x, double dt_s);
  void reset() { started_ = false; }
  [[nodiscard]] const Vec& value() const { return x_; }
  [[nodiscard]] bool started() const { return started_; }

  static constexpr double kMaxGapS = 0.25;

 private:
  PoseFilterOptions o_;
  bool started_ = false;
  Vec x_{};
  Vec dx_{};
};
using OneEuro3 = OneEuro<3>;

// alpha = r / (1 + r), r = 2 pi cutoff dt (the exponential smoothing factor of a
// first-order low-pass with that cutoff, sampled every dt).
[[nodiscard]] double one_euro_alpha(double cutoff_hz, double dt_s);

// Positions (metres) and rotations (unit quaternions, sign-aligned, renormalised) of the
// glasses and the wand. An untracked target keeps its filtered pose.
class PoseFilter {
 public:
  explicit PoseFilter(PoseFilterOptions o = {});
  // The frame with its poses filtered (unchanged when disabled).
  [[nodiscard]] InputFrame apply(const InputFrame& frame);
  [[nodiscard]] const PoseFilterOptions& options() const { return o_; }

 private:
  struct Target {
    OneEuro3 position;
    OneEuro<4> rotation;  // components of the input aligned to the previous one (q ~ -q)
    DQuat last_in{1.0, 0.0, 0.0, 0.0};
    Pose out;
    std::uint64_t last_us = 0;
    bool seen = false;
  };
  Pose filter_target(Target& t, const Pose& in, bool tracked, std::uint64_t now_us);

  PoseFilterOptions o_;
  Target glasses_;
  Target wand_;
};

}  // namespace imc::master
