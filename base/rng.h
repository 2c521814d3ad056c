// The project's seeded random numbers: splitmix64, whose output sequence is fixed by
// its definition, mapped to ranges with integer arithmetic only (std::*_distribution
// differs between standard libraries, so a seed would not replay the same on mingw).
// Plain values, single-threaded. Drives test scheduling, jitter and script noise,
// never replicated state.
#pragma once

#include <cstdint>

namespace imc::base {

// One splitmix64 output for the state `x`: a well-mixed 64-bit hash of x. Rng below is
// the sequence splitmix64(seed + k * kSplitMixGamma), k = 1, 2, ...
inline constexpr std::uint64_t kSplitMixGamma = 0x9E3779B97F4A7C15ull;
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + kSplitMixGamma;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next64() {
    const std::uint64_t out = splitmix64(s_);
    s_ += kSplitMixGamma;
    return out;
  }
  std::uint32_t next32() { return static_cast<std::uint32_t>(next64() >> 32); }
  // Uniform in [0, n) for 0 < n < 2^32 (multiply-shift of 32 random bits).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>((std::uint64_t{next32()} * n) >> 32);
  }
  // Uniform in [lo, hi] (hi - lo < 2^32 - 1).
  std::uint64_t between(std::uint64_t lo, std::uint64_t hi) {
    return lo + below(static_cast<std::uint32_t>(hi - lo + 1));
  }
  // True with probability parts_per_million / 10^6.
  bool chance_ppm(std::uint64_t parts_per_million) { return below(1000000) < parts_per_million; }
  // Uniform float in [0, 1) from 24 random bits.
  float unit() { return static_cast<float>(next32() >> 8) * (1.0f / 16777216.0f); }

 private:
  std::uint64_t s_;
};

}  // namespace imc::base
