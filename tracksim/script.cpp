#include "tracksim/script.h"

#include "base/det_math.h"
#include "base/rng.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

namespace imc::tracksim {

// ---------------------------------------------------------------- deterministic math
// (sin/cos of degrees: base/det_math.h sincos_degrees)

namespace {

using Quat = std::array<double, 4>;

Quat multiply(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// a*(1-u) + b*u: exactly a at u = 0 and exactly b at u = 1.
double mix(double a, double b, double u) {
  return a * (1.0 - u) + b * u;
}

double smoothstep(double u) {
  return u * u * (3.0 - 2.0 * u);
}

Quat nlerp(const Quat& a, const Quat& b_in, double u) {
  if (u <= 0.0) return a;
  if (u >= 1.0) return b_in;
  Quat b = b_in;
  const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (d < 0.0)
    for (double& v : b) v = -v;  // the shorter arc
  Quat q;
  for (int i = 0; i < 4; ++i) q[i] = mix(a[i], b[i], u);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n == 0.0) return a;
  for (double& v : q) v = v / n;
  return q;
}

protocol::TrackedPose evaluate(const std::vector<Waypoint>& path, double t) {
  if (t <= path.front().time_s) return path.front().pose;
  if (t >= path.back().time_s) return path.back().pose;
  const auto next =
      std::upper_bound(path.begin(), path.end(), t,
                       [](double value, const Waypoint& w) { return value < w.time_s; });
  const Waypoint& b = *next;
  const Waypoint& a = *(next - 1);
  double u = (t - a.time_s) / (b.time_s - a.time_s);
  if (b.arrive == Interpolation::smooth) u = smoothstep(u);
  protocol::TrackedPose p;
  for (int i = 0; i < 3; ++i) p.position[i] = mix(a.pose.position[i], b.pose.position[i], u);
  p.rotation = nlerp(a.pose.rotation, b.pose.rotation, u);
  return p;
}

// splitmix64 (base/rng.h), here used as a hash of (seed, salt, key).
double hash_unit(std::uint64_t seed, std::uint64_t salt, std::uint64_t key) {
  using base::splitmix64;
  const std::uint64_t h = splitmix64(seed ^ splitmix64(salt ^ splitmix64(key)));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
}
double hash_signed(std::uint64_t seed, std::uint64_t salt, std::uint64_t key) {
  return 2.0 * hash_unit(seed, salt, key) - 1.0;
}
std::uint64_t bits_of(double t) {
  std::uint64_t b = 0;
  std::memcpy(&b, &t, sizeof b);
  return b;
}

constexpr double kTremorPeriodS = 0.125;

// Smooth value noise in [-1, 1]: hashed values on a 0.125 s lattice, smoothstep between.
double tremor(std::uint64_t seed, std::uint64_t axis, double t) {
  const double cell = std::floor(t / kTremorPeriodS);
  const double u = smoothstep(t / kTremorPeriodS - cell);
  const auto i = static_cast<std::uint64_t>(static_cast<std::int64_t>(cell));
  return mix(hash_signed(seed, 0x200 + axis, i), hash_signed(seed, 0x200 + axis, i + 1), u);
}

void append_time(std::string& out, double t) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed);
  if (ec == std::errc()) out.append(buf, end);
}

}  // namespace

std::array<double, 4> ypr_degrees_to_quaternion(double yaw_deg, double pitch_deg, double roll_deg) {
  const auto y = base::det::sincos_degrees(yaw_deg / 2.0);
  const auto p = base::det::sincos_degrees(pitch_deg / 2.0);
  const auto r = base::det::sincos_degrees(roll_deg / 2.0);
  return multiply(multiply({y.cos, 0.0, y.sin, 0.0}, {p.cos, p.sin, 0.0, 0.0}),
                  {r.cos, 0.0, 0.0, r.sin});
}

// ---------------------------------------------------------------- evaluation

double TrackSimScript::duration_s() const {
  if (loop_s_ > 0.0) return loop_s_;
  double end = 0.0;
  for (const auto& w : glasses_) end = std::max(end, w.time_s);
  for (const auto& w : joystick_) end = std::max(end, w.time_s);
  for (const auto& e : buttons_) end = std::max(end, e.time_s);
  for (const auto& k : trigger_) end = std::max(end, k.time_s);
  for (const auto& h : hidden_) end = std::max(end, h.to_s);
  return end;
}

protocol::SimSample TrackSimScript::sample(double time_s) const {
  const double t = time_s >= 0.0 ? time_s : 0.0;  // also maps NaN to 0
  const double local = loop_s_ > 0.0 ? std::fmod(t, loop_s_) : t;
  const std::uint64_t key = bits_of(t);
  protocol::SimSample out;
  bool hide[3] = {false, false, false};
  for (const auto& h : hidden_)
    if (local >= h.from_s && local < h.to_s) hide[static_cast<int>(h.what)] = true;
  for (const auto& d : dropouts_)
    if (hash_unit(seed_, 0x300 + static_cast<std::uint64_t>(d.what), key) < d.probability)
      hide[static_cast<int>(d.what)] = true;
  out.skip_reply = hide[static_cast<int>(DropTarget::reply)];

  const double noise_m = tracking_noise_mm_ / 1000.0;
  const double tremor_m = tremor_mm_ / 1000.0;
  if (!glasses_.empty() && !hide[static_cast<int>(DropTarget::glasses)]) {
    protocol::TrackedPose p = evaluate(glasses_, local);
    if (noise_m > 0.0)
      for (int i = 0; i < 3; ++i) p.position[i] += noise_m * hash_signed(seed_, 0x100 + i, key);
    out.frame.glasses = p;
  }
  if (!joystick_.empty() && !hide[static_cast<int>(DropTarget::joystick)]) {
    protocol::TrackedPose p = evaluate(joystick_, local);
    for (int i = 0; i < 3; ++i) {
      if (noise_m > 0.0) p.position[i] += noise_m * hash_signed(seed_, 0x108 + i, key);
      if (tremor_m > 0.0)
        p.position[i] += tremor_m * tremor(seed_, static_cast<std::uint64_t>(i), t);
    }
    out.frame.joystick = p;
  }
  if (!joystick_.empty() || !buttons_.empty() || !trigger_.empty()) {
    protocol::JoystickButtons b;
    bool state[4] = {false, false, false, false};
    for (const auto& e : buttons_)
      if (e.time_s <= local) state[e.button] = e.pressed;  // events are in time order
    b.pull_out = state[0];
    b.cursor_up = state[1];
    b.push_in = state[2];
    b.cursor_down = state[3];
    if (!trigger_.empty()) {
      if (local <= trigger_.front().time_s) {
        b.trigger = trigger_.front().value;
      } else if (local >= trigger_.back().time_s) {
        b.trigger = trigger_.back().value;
      } else {
        const auto next =
            std::upper_bound(trigger_.begin(), trigger_.end(), local,
                             [](double v, const TriggerKey& k) { return v < k.time_s; });
        const TriggerKey& k1 = *next;
        const TriggerKey& k0 = *(next - 1);
        b.trigger = mix(k0.value, k1.value, (local - k0.time_s) / (k1.time_s - k0.time_s));
      }
    }
    out.frame.buttons = b;
  }
  return out;
}

std::string dump_lines(const protocol::SampleSource& source, double rate_hz,
                       std::uint64_t first_tick, std::uint64_t ticks) {
  std::string out;
  for (std::uint64_t i = first_tick; i < first_tick + ticks; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const protocol::SimSample s = source(t);
    if (s.skip_reply) continue;
    auto line = protocol::write_reply(s.frame);
    if (!line.ok()) continue;  // sources only produce finite numbers and valid names
    append_time(out, t);
    out += ' ';
    out += line.value();
  }
  return out;
}

}  // namespace imc::tracksim
