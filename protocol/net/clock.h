// The time source of the transport and of imc-tracksim, injectable so that tests and
// replays drive time by hand instead of sleeping. Monotonic, arbitrary epoch.
// SteadyClock is safe from any thread; ManualClock is for one thread (tests).
// Not on the replicated path (the master stamps input frames with this time).
#pragma once

#include <chrono>

namespace imc::protocol::net {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::chrono::nanoseconds now() const = 0;
};

class SteadyClock final : public Clock {
 public:
  std::chrono::nanoseconds now() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::steady_clock::now().time_since_epoch());
  }
};

// A clock that only moves when told to.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::chrono::nanoseconds start = std::chrono::nanoseconds{0})
      : now_(start) {}
  std::chrono::nanoseconds now() const override { return now_; }
  void set(std::chrono::nanoseconds t) { now_ = t; }
  void advance(std::chrono::nanoseconds dt) { now_ += dt; }

 private:
  std::chrono::nanoseconds now_;
};

// Seconds between two readings, as a double (the tracking simulator's script time).
inline double seconds_between(std::chrono::nanoseconds from, std::chrono::nanoseconds to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace imc::protocol::net
