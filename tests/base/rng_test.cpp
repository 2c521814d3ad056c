// base::Rng: the splitmix64 sequence is fixed by its definition (golden values), and the
// range mappings stay inside their ranges.
#include "base/rng.h"

#include <doctest/doctest.h>

#include <cstdint>

TEST_CASE("rng: splitmix64's published sequence for seed 0") {
  // The first outputs of splitmix64 seeded with 0 (Vigna's reference implementation).
  imc::base::Rng rng(0);
  CHECK(rng.next64() == 0xE220A8397B1DCDAFull);
  CHECK(rng.next64() == 0x6E789E6AA1B965F4ull);
  CHECK(rng.next64() == 0x06C45D188009454Full);
  // The stateless form is the same mix: output k is splitmix64(seed + (k - 1) * gamma).
  CHECK(imc::base::splitmix64(0) == 0xE220A8397B1DCDAFull);
  CHECK(imc::base::splitmix64(imc::base::kSplitMixGamma) == 0x6E789E6AA1B965F4ull);
}

TEST_CASE("rng: ranges") {
  imc::base::Rng rng(42);
  for (int i = 0; i < 10000; ++i) {
    CHECK(rng.below(7) < 7u);
    const std::uint64_t b = rng.between(5, 9);
    CHECK(b >= 5u);
    CHECK(b <= 9u);
    const float u = rng.unit();
    CHECK(u >= 0.0f);
    CHECK(u < 1.0f);
  }
  CHECK_FALSE(rng.chance_ppm(0));
  CHECK(rng.chance_ppm(1000000));
}
