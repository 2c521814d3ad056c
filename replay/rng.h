// The harness's seeded random numbers: splitmix64, whose output sequence is fixed by
// its definition, mapped to ranges with integer arithmetic only (std::*_distribution
// differs between standard libraries, so a jitter seed would not replay the same on
// mingw). Plain value, single-threaded; drives test scheduling, never replicated state.
#pragma once

#include <cstdint>

namespace imc::replay {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next64() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n) for 0 < n < 2^32 (multiply-shift of 32 random bits).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>(((next64() >> 32) * n) >> 32);
  }
  // Uniform in [lo, hi] (hi - lo < 2^32 - 1).
  std::uint64_t between(std::uint64_t lo, std::uint64_t hi) {
    return lo + below(static_cast<std::uint32_t>(hi - lo + 1));
  }
  // True with probability parts_per_million / 10^6.
  bool chance_ppm(std::uint64_t parts_per_million) { return below(1000000) < parts_per_million; }

 private:
  std::uint64_t s_;
};

}  // namespace imc::replay
