// The steady cursor's One Euro filter (master/pose_filter.h): off passes frames
// unchanged, constant input stays bit-exact, jitter at rest drops >= 5x on tremor-like
// noise, the lag at 1 m/s stays within one 50 Hz tick, q and -q are one rotation, a gap
// restarts the filter, and the same stream gives the same bits. The capture figures on
// recorded tremor are in bench/master_cursor_bench.cpp.
#include "master/pose_filter.h"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "base/rng.h"

namespace imc::master {
namespace {

constexpr std::uint64_t kTickUs = 20000;

PoseFilterOptions on() {
  PoseFilterOptions o;
  o.enabled = true;
  return o;
}

InputFrame frame_at(std::uint64_t t_us, DVec3 wand) {
  InputFrame f;
  f.timestamp_us = t_us;
  f.joystick.position = wand;
  f.glasses.position = {0.0, 1.7, 0.3};
  f.joystick_tracked = f.glasses_tracked = true;
  return f;
}

// 2 mm tremor at 9 Hz plus 1.5 mm uniform-ish tracking noise, as the tracksim scripts.
double noise(base::Rng& rng, int i, int axis) {
  const double u = (static_cast<double>(rng.unit()) - 0.5) * 2.0 * 1.5e-3 * 1.7320508;
  return 2e-3 * std::sin(2.0 * 3.14159265358979 * 9.0 * i * 0.02 + axis) + u;
}

double stddev(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size()));
}

TEST_CASE("a disabled filter passes frames unchanged") {
  PoseFilter f;
  InputFrame in = frame_at(kTickUs, {0.1, 1.2, -0.3});
  in.joystick.rotation = {0.0, 1.0, 0.0, 0.0};
  CHECK(f.apply(in) == in);
  in.timestamp_us += kTickUs;
  in.joystick.position[0] = 0.5;
  CHECK(f.apply(in) == in);
}

TEST_CASE("constant input stays bit-exact and the first sample passes through") {
  PoseFilter f(on());
  const DVec3 p{0.123456789, 1.3, -0.25};
  for (int i = 0; i < 200; ++i) {
    const InputFrame out = f.apply(frame_at(kTickUs * (i + 1), p));
    CHECK(out.joystick.position == p);
    CHECK(out.glasses.position == DVec3{0.0, 1.7, 0.3});
  }
}

TEST_CASE("alpha is r / (1 + r) and 1 for no cutoff or no time") {
  CHECK(one_euro_alpha(0.0, 0.02) == 1.0);
  CHECK(one_euro_alpha(1.0, 0.0) == 1.0);
  const double r = 0x1.921fb54442d18p+2 * 0.5 * 0.02;
  CHECK(one_euro_alpha(0.5, 0.02) == r / (1.0 + r));
}

TEST_CASE("jitter at rest drops at least five times") {
  PoseFilter f(on());
  base::Rng rng(7);
  std::vector<double> raw_x, out_x;
  for (int i = 0; i < 1500; ++i) {
    const DVec3 p{0.2 + noise(rng, i, 0), 1.3 + noise(rng, i, 1), noise(rng, i, 2)};
    const InputFrame out = f.apply(frame_at(kTickUs * (i + 1), p));
    if (i < 250) continue;  // settled
    raw_x.push_back(p[0]);
    out_x.push_back(out.joystick.position[0]);
  }
  const double before = stddev(raw_x), after = stddev(out_x);
  MESSAGE("jitter std raw " << before * 1e3 << " mm, filtered " << after * 1e3 << " mm");
  CHECK(after * 5.0 <= before);
}

TEST_CASE("the lag at 1 m/s is at most one 50 Hz tick") {
  PoseFilter f(on());
  double lag_sum = 0.0;
  int n = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = static_cast<double>(i) * 0.02;  // 1 m/s along x
    const InputFrame out = f.apply(frame_at(kTickUs * (i + 1), {x, 1.3, 0.0}));
    if (i < 50) continue;                             // steady state
    lag_sum += (x - out.joystick.position[0]) / 1.0;  // seconds at 1 m/s
    ++n;
  }
  const double lag_s = lag_sum / n;
  MESSAGE("lag at 1 m/s: " << lag_s * 1e3 << " ms");
  CHECK(lag_s > 0.0);
  CHECK(lag_s <= 0.020);
}

TEST_CASE("q and -q are one rotation: the filtered rotation does not flip") {
  PoseFilter f(on());
  const double h = std::sqrt(0.5);
  for (int i = 0; i < 20; ++i) {
    InputFrame in = frame_at(kTickUs * (i + 1), {0.0, 1.3, 0.0});
    in.joystick.rotation = i % 2 ? DQuat{-h, 0.0, -h, 0.0} : DQuat{h, 0.0, h, 0.0};
    const DQuat q = f.apply(in).joystick.rotation;
    CHECK(std::abs(std::abs(q[0]) - h) < 1e-12);
    CHECK(std::abs(std::abs(q[2]) - h) < 1e-12);
    CHECK(q[0] * q[2] > 0.0);
  }
}

TEST_CASE("an untracked wand keeps its filtered pose; a gap over 0.25 s restarts") {
  PoseFilter f(on());
  (void)f.apply(frame_at(kTickUs, {0.0, 1.3, 0.0}));
  const InputFrame moved = f.apply(frame_at(2 * kTickUs, {0.1, 1.3, 0.0}));
  CHECK(moved.joystick.position[0] > 0.0);
  CHECK(moved.joystick.position[0] < 0.1);
  InputFrame lost = frame_at(3 * kTickUs, {0.5, 1.3, 0.0});
  lost.joystick_tracked = false;
  CHECK(f.apply(lost).joystick.position == moved.joystick.position);
  const InputFrame back = f.apply(frame_at(3 * kTickUs + 300000, {0.7, 1.3, 0.0}));
  CHECK(back.joystick.position == DVec3{0.7, 1.3, 0.0});
}

TEST_CASE("the same stream gives the same bits") {
  auto run = [] {
    PoseFilter f(on());
    base::Rng rng(3);
    std::vector<std::uint64_t> bits;
    for (int i = 0; i < 500; ++i) {
      const DVec3 p{0.3 * i * 0.02 + noise(rng, i, 0), 1.3 + noise(rng, i, 1), 0.0};
      for (double c : f.apply(frame_at(kTickUs * (i + 1), p)).joystick.position)
        bits.push_back(std::bit_cast<std::uint64_t>(c));
    }
    return bits;
  };
  CHECK(run() == run());
}

}  // namespace
}  // namespace imc::master
