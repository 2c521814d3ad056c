// det_math: accuracy against libm (which is allowed in tests, never in base/ or mesh/), golden
// bit patterns that catch an algorithm change or FMA contraction, and edge cases.
#include "base/det_math.h"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>

namespace det = imc::base::det;

namespace {

// Distance in units in the last place, over the ordered integer view of doubles.
std::int64_t ulp_diff(double a, double b) {
  auto key = [](double v) {
    const auto i = std::bit_cast<std::int64_t>(v);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = key(a) - key(b);
  return d < 0 ? -d : d;
}

template <class F, class G>
std::int64_t max_ulp(F ours, G reference, double lo, double hi, int n) {
  std::int64_t worst = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + (hi - lo) * (static_cast<double>(i) / n);
    const std::int64_t d = ulp_diff(ours(x), reference(x));
    if (d > worst) worst = d;
  }
  return worst;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

}  // namespace

TEST_CASE("det sin/cos stay within 1 ulp of libm over the useful range") {
  auto s = [](double x) { return det::sin(x); };
  auto c = [](double x) { return det::cos(x); };
  auto ls = [](double x) { return std::sin(x); };
  auto lc = [](double x) { return std::cos(x); };
  CHECK(max_ulp(s, ls, -8.0, 8.0, 400000) <= 1);
  CHECK(max_ulp(c, lc, -8.0, 8.0, 400000) <= 1);
  CHECK(max_ulp(s, ls, -1e-3, 1e-3, 100000) <= 1);
  CHECK(max_ulp(s, ls, 100.0, 1e6, 100000) <= 1);
  CHECK(max_ulp(c, lc, 100.0, 1e6, 100000) <= 1);
  // Near multiples of pi/2 the result is tiny; the three-part reduction keeps it accurate.
  for (int k = 1; k < 2000; ++k) {
    const double x = k * det::kHalfPi;
    CHECK(std::abs(det::sin(x) - std::sin(x)) <= 1e-30 + 4e-16 * std::abs(std::sin(x)));
    CHECK(std::abs(det::cos(x) - std::cos(x)) <= 1e-30 + 4e-16 * std::abs(std::cos(x)));
  }
}

TEST_CASE("det sincos equals sin and cos bit for bit") {
  for (int i = -5000; i <= 5000; ++i) {
    const double x = i * 0.00731;
    const auto sc = det::sincos(x);
    REQUIRE(bits(sc.sin) == bits(det::sin(x)));
    REQUIRE(bits(sc.cos) == bits(det::cos(x)));
    const auto scf = det::sincos(static_cast<float>(x));
    REQUIRE(scf.sin == det::sin(static_cast<float>(x)));
    REQUIRE(scf.cos == det::cos(static_cast<float>(x)));
  }
}

TEST_CASE("det exp stays within 1 ulp of libm") {
  auto e = [](double x) { return det::exp(x); };
  auto le = [](double x) { return std::exp(x); };
  CHECK(max_ulp(e, le, -20.0, 20.0, 400000) <= 1);
  CHECK(max_ulp(e, le, -700.0, 709.0, 200000) <= 1);
  CHECK(max_ulp(e, le, -1e-6, 1e-6, 10000) <= 1);
  // Subnormal results: absolute error below the smallest subnormal.
  CHECK(max_ulp(e, le, -745.0, -708.5, 20000) <= 1);
}

TEST_CASE("det atan/atan2/asin/acos stay within 2 ulp of libm") {
  auto a = [](double x) { return det::atan(x); };
  auto la = [](double x) { return std::atan(x); };
  CHECK(max_ulp(a, la, -4.0, 4.0, 400000) <= 1);
  CHECK(max_ulp(a, la, 4.0, 1e6, 100000) <= 1);
  auto as = [](double x) { return det::asin(x); };
  auto las = [](double x) { return std::asin(x); };
  auto ac = [](double x) { return det::acos(x); };
  auto lac = [](double x) { return std::acos(x); };
  CHECK(max_ulp(as, las, -1.0, 1.0, 400000) <= 2);
  CHECK(max_ulp(ac, lac, -1.0, 1.0, 400000) <= 2);
  std::int64_t worst = 0;
  for (int i = 0; i < 3600; ++i) {
    const double angle = -3.14159 + i * (6.28318 / 3600);
    for (const double r : {1e-3, 0.7, 1.0, 250.0}) {
      const double y = r * std::sin(angle);
      const double x = r * std::cos(angle);
      const std::int64_t d = ulp_diff(det::atan2(y, x), std::atan2(y, x));
      if (d > worst) worst = d;
    }
  }
  CHECK(worst <= 2);
}

TEST_CASE("det functions: golden bit patterns (algorithm or FMA contraction change)") {
  CHECK(bits(det::sin(0.5)) == 0x3fdeaee8744b05f0ULL);
  CHECK(bits(det::sin(2.0)) == 0x3fed18f6ead1b446ULL);
  CHECK(bits(det::cos(1.0)) == 0x3fe14a280fb5068cULL);
  CHECK(bits(det::cos(100.0)) == 0x3feb981dbf665fdfULL);
  CHECK(bits(det::sin(-3.0)) == 0xbfc210386db6d55bULL);
  CHECK(bits(det::exp(1.0)) == 0x4005bf0a8b14576aULL);
  CHECK(bits(det::exp(-2.5)) == 0x3fb50385c094f425ULL);
  CHECK(bits(det::exp(10.0)) == 0x40d5829dcf950560ULL);
  CHECK(bits(det::atan(0.3)) == 0x3fd2a73a661eaf06ULL);
  CHECK(bits(det::atan2(-1.0, -2.0)) == 0xc0056c6e7397f5aeULL);
  CHECK(bits(det::acos(0.25)) == 0x3ff51700e0c14b25ULL);
  CHECK(bits(det::asin(-0.75)) == 0xbfeb235315c680dcULL);
  CHECK(bits(det::gaussian_falloff(0.5, 1.0)) == 0x3fd4c71b2477ab20ULL);
  CHECK(std::bit_cast<std::uint32_t>(det::sin(0.5f)) == 0x3ef57744U);
}

TEST_CASE("det functions: symmetry and exact values") {
  for (int i = 1; i < 1000; ++i) {
    const double x = i * 0.0123;
    REQUIRE(bits(det::sin(-x)) == bits(-det::sin(x)));
    REQUIRE(bits(det::cos(-x)) == bits(det::cos(x)));
    REQUIRE(bits(det::atan(-x)) == bits(-det::atan(x)));
    REQUIRE(bits(det::atan2(-x, 1.5)) == bits(-det::atan2(x, 1.5)));
  }
  CHECK(bits(det::sin(0.0)) == bits(0.0));
  CHECK(bits(det::sin(-0.0)) == bits(-0.0));
  CHECK(det::cos(0.0) == 1.0);
  CHECK(det::exp(0.0) == 1.0);
  CHECK(det::sin(det::kPi) == std::sin(det::kPi));  // 1.2246467991473532e-16
  CHECK(det::cos(det::kPi) == -1.0);
  CHECK(det::atan2(0.0, -1.0) == det::kPi);
  CHECK(bits(det::atan2(-0.0, -1.0)) == bits(-det::kPi));
  CHECK(bits(det::atan2(-0.0, 1.0)) == bits(-0.0));
  CHECK(det::atan2(1.0, 0.0) == det::kHalfPi);
  CHECK(det::atan2(1.0, 1.0) == det::kPi / 4);
  CHECK(det::acos(-1.0) == det::kPi);
  CHECK(det::acos(1.0) == 0.0);
  CHECK(det::asin(1.0) == det::kHalfPi);
  CHECK(det::sqrt(2.0) == std::sqrt(2.0));
}

TEST_CASE("det functions: NaN, infinities and the documented domain limits") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t canonical_nan = bits(nan);
  CHECK(bits(det::sin(inf)) == canonical_nan);
  CHECK(bits(det::cos(-inf)) == canonical_nan);
  CHECK(bits(det::sin(nan)) == canonical_nan);
  CHECK(bits(det::sin(0x1p53)) == canonical_nan);  // outside |x| <= 2^52
  CHECK(std::isfinite(det::sin(0x1p52)));
  CHECK(std::abs(det::sin(0x1p52)) <= 1.0);
  CHECK(det::exp(inf) == inf);
  CHECK(det::exp(-inf) == 0.0);
  CHECK(det::exp(710.0) == inf);
  CHECK(det::exp(-746.0) == 0.0);
  CHECK(bits(det::exp(nan)) == canonical_nan);
  CHECK(det::atan(inf) == det::kHalfPi);
  CHECK(det::atan(-inf) == -det::kHalfPi);
  CHECK(det::atan2(inf, -inf) == 3 * det::kPi / 4);
  CHECK(bits(det::atan2(nan, 1.0)) == canonical_nan);
  CHECK(bits(det::acos(1.0000001)) == canonical_nan);
  CHECK(bits(det::asin(-2.0)) == canonical_nan);
}

TEST_CASE("gaussian_falloff: 1 at the centre, exp(-4.5) at the radius edge, 0 outside") {
  CHECK(det::gaussian_falloff(0.0, 0.2) == 1.0);
  CHECK(det::gaussian_falloff(0.1, 0.2) == det::exp(-4.5 * 0.25));
  CHECK(std::abs(det::gaussian_falloff(0.19999999, 0.2) - std::exp(-4.5)) < 1e-8);
  CHECK(det::gaussian_falloff(0.2, 0.2) == 0.0);
  CHECK(det::gaussian_falloff(5.0, 0.2) == 0.0);
  CHECK(det::gaussian_falloff(-0.1, 0.2) == det::gaussian_falloff(0.1, 0.2));
  CHECK(det::gaussian_falloff(0.0, 0.0) == 0.0);
  CHECK(det::gaussian_falloff(0.0, -1.0) == 0.0);
  CHECK(det::gaussian_falloff(std::numeric_limits<double>::quiet_NaN(), 1.0) == 0.0);
  double previous = 2.0;
  for (int i = 0; i < 100; ++i) {
    const double w = det::gaussian_falloff(i * 0.01, 1.0);
    REQUIRE(w < previous);  // strictly decreasing in distance
    previous = w;
  }
  CHECK(det::gaussian_falloff(0.05f, 0.1f) == static_cast<float>(det::exp(-4.5 * 0.25)));
}

TEST_CASE("det_math: sincos_degrees is exact on quadrants and has no negative zero") {
  for (int q = -8; q <= 8; ++q) {
    const auto sc = det::sincos_degrees(90.0 * q);
    const int k = ((q % 4) + 4) % 4;
    CHECK(sc.sin == (k == 1 ? 1.0 : k == 3 ? -1.0 : 0.0));
    CHECK(sc.cos == (k == 0 ? 1.0 : k == 2 ? -1.0 : 0.0));
    CHECK_FALSE(std::signbit(sc.sin == 0.0 ? sc.sin : 1.0));
    CHECK_FALSE(std::signbit(sc.cos == 0.0 ? sc.cos : 1.0));
  }
  for (double deg = -720.0; deg <= 720.0; deg += 0.37) {
    const auto sc = det::sincos_degrees(deg);
    const double x = deg * (3.14159265358979323846 / 180.0);
    CHECK(std::abs(sc.sin - std::sin(x)) < 1e-14);  // x itself is rounded
    CHECK(std::abs(sc.cos - std::cos(x)) < 1e-14);
  }
  // Golden bits: the motion scripts' replies depend on them.
  CHECK(bits(det::sincos_degrees(30.0).sin) == bits(0.49999999999999994));
}
