// The One Euro pose filter (see pose_filter.h).
#include "master/pose_filter.h"

#include "base/det_math.h"

namespace imc::master {

double one_euro_alpha(double cutoff_hz, double dt_s) {
  if (!(cutoff_hz > 0.0) || !(dt_s > 0.0)) return 1.0;
  const double r = base::det::kTwoPi * cutoff_hz * dt_s;
  return r / (1.0 + r);
}

template <std::size_t N>
typename OneEuro<N>::Vec OneEuro<N>::filter(const Vec& x, double dt_s) {
  if (!started_ || dt_s > kMaxGapS) {
    started_ = true;
    x_ = x;
    dx_ = Vec{};
    return x_;
  }
  if (!(dt_s > 0.0)) return x_;
  const double ad = one_euro_alpha(o_.d_cutoff_hz, dt_s);
  double speed2 = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double raw = (x[i] - x_[i]) / dt_s;
    dx_[i] = dx_[i] + ad * (raw - dx_[i]);
    speed2 += dx_[i] * dx_[i];
  }
  const double speed = base::det::sqrt(speed2);
  const double moving = speed > o_.speed_floor_m_per_s ? speed - o_.speed_floor_m_per_s : 0.0;
  const double cutoff = o_.min_cutoff_hz + o_.beta_s_per_m * moving;
  const double a = one_euro_alpha(cutoff, dt_s);
  for (std::size_t i = 0; i < N; ++i) x_[i] = x_[i] + a * (x[i] - x_[i]);
  return x_;
}

template class OneEuro<3>;
template class OneEuro<4>;

PoseFilter::PoseFilter(PoseFilterOptions o) : o_(o) {
  glasses_.position = OneEuro3(o);
  glasses_.rotation = OneEuro<4>(o);
  wand_.position = OneEuro3(o);
  wand_.rotation = OneEuro<4>(o);
}

Pose PoseFilter::filter_target(Target& t, const Pose& in, bool tracked, std::uint64_t now_us) {
  if (!tracked && t.seen) return t.out;  // a held pose: keep the filtered one
  const double dt_s =
      t.seen && now_us > t.last_us ? static_cast<double>(now_us - t.last_us) * 1e-6 : 0.0;
  if (t.seen && now_us > t.last_us + static_cast<std::uint64_t>(OneEuro3::kMaxGapS * 1e6)) {
    t.position.reset();
    t.rotation.reset();
  }
  // q and -q are the same rotation: align the input with the previous one so the
  // components move continuously.
  DQuat q = in.rotation;
  const DQuat& p = t.last_in;
  if (q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3] < 0.0) {
    for (double& c : q) c = -c;
  }
  t.last_in = q;
  t.out.position = t.position.filter(in.position, dt_s);
  DQuat r = t.rotation.filter(q, dt_s);
  const double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
  if (n2 > 0.0) {
    const double n = base::det::sqrt(n2);
    for (double& c : r) c /= n;
  } else {
    r = q;
  }
  t.out.rotation = r;
  t.last_us = now_us;
  t.seen = true;
  return t.out;
}

InputFrame PoseFilter::apply(const InputFrame& frame) {
  if (!o_.enabled) return frame;
  InputFrame f = frame;
  f.glasses = filter_target(glasses_, frame.glasses, frame.glasses_tracked, frame.timestamp_us);
  f.joystick = filter_target(wand_, frame.joystick, frame.joystick_tracked, frame.timestamp_us);
  return f;
}

}  // namespace imc::master
