// Deterministic transcendentals from + - * / and sqrt only (see det_math.h).
// Constants are hexadecimal literals, so their bits do not depend on a compiler's
// decimal conversion; they were computed at 300-bit precision (mpmath).
#include "base/det_math.h"

#include <bit>
#include <cstdint>
#include <limits>

namespace imc::base::det {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Round to the nearest integer (ties to even) for |v| < 2^51 without libm.
constexpr double kRoundMagic = 0x1.8p52;
inline double round_nearest(double v) {
  return (v + kRoundMagic) - kRoundMagic;
}

inline double abs(double v) {
  return v < 0.0 ? -v : v;
}
inline bool is_nan(double v) {
  return v != v;
}

// ---- sin / cos ----------------------------------------------------------------
// pi/2 = kPio2_1 + kPio2_2 + kPio2_3 (+ 2^-122 error); the first two have 33
// significant bits, so n * kPio2_1 and n * kPio2_2 are exact for |n| < 2^20.
constexpr double kPio2_1 = 0x1.921fb544p+0;
constexpr double kPio2_2 = 0x1.0b4611a6p-34;
constexpr double kPio2_3 = 0x1.3198a2e037073p-69;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;

// 1/n! for the Taylor series; constexpr division is correctly rounded, so these
// bits are the same on every compiler.
constexpr double inv_factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;  // exact up to 18! (< 2^53 * 2^k, trailing zeros)
  return 1.0 / f;
}

// sin(hi + lo) for |hi + lo| <= pi/4 (+ tiny), |lo| <= ulp(hi):
// hi + hi^3 * (-1/3! + z/5! - ... ) + lo * (1 - z/2), z = hi^2, truncated after 1/17!.
double kernel_sin(double hi, double lo) {
  const double z = hi * hi;
  const double p = -inv_factorial(3) +
                   z * (inv_factorial(5) +
                        z * (-inv_factorial(7) +
                             z * (inv_factorial(9) +
                                  z * (-inv_factorial(11) +
                                       z * (inv_factorial(13) +
                                            z * (-inv_factorial(15) + z * inv_factorial(17)))))));
  return hi + (hi * z * p + lo * (1.0 - 0.5 * z));
}

// cos(hi + lo) = 1 - z/2 + z^2 * (1/4! - z/6! + ...) - hi * lo, truncated after 1/18!.
// 1 - z/2 is split into its rounded value w and exact error ((1 - w) - z/2).
double kernel_cos(double hi, double lo) {
  const double z = hi * hi;
  const double q = inv_factorial(4) +
                   z * (-inv_factorial(6) +
                        z * (inv_factorial(8) +
                             z * (-inv_factorial(10) +
                                  z * (inv_factorial(12) +
                                       z * (-inv_factorial(14) +
                                            z * (inv_factorial(16) - z * inv_factorial(18)))))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + (z * z * q - hi * lo));
}

struct Reduced {
  double hi;
  double lo;
  unsigned quadrant;  // n mod 4
};

// x = n * pi/2 + (hi + lo), |hi| <= pi/4 (+ a rounding), for |x| <= 2^52.
Reduced reduce_pio2(double x) {
  const double fn = round_nearest(x * kTwoOverPi);
  const double t = x - fn * kPio2_1;  // exact for |n| < 2^20 (Sterbenz)
  const double w2 = fn * kPio2_2;
  const double r = t - w2;
  const double e = (t - r) - w2;  // t - w2 == r + e (Fast2Sum, |t| >= |w2|)
  const double w3 = fn * kPio2_3 - e;
  const double hi = r - w3;
  const double lo = (r - hi) - w3;
  const auto n = static_cast<std::int64_t>(fn);
  return {hi, lo, static_cast<unsigned>(n & 3)};
}

constexpr double kSinTiny = 0x1p-27;  // below this sin x == x and cos x == 1 in double
constexpr double kTrigMax = 0x1p52;

}  // namespace

SinCos<double> sincos(double x) {
  const double ax = abs(x);
  if (!(ax <= kTrigMax)) return {kNaN, kNaN};  // NaN, inf, or out of the domain
  if (ax < kSinTiny) return {x, 1.0};
  const Reduced r = reduce_pio2(x);
  const double s = kernel_sin(r.hi, r.lo);
  const double c = kernel_cos(r.hi, r.lo);
  switch (r.quadrant) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

double sin(double x) {
  const double ax = abs(x);
  if (!(ax <= kTrigMax)) return kNaN;
  if (ax < kSinTiny) return x;
  const Reduced r = reduce_pio2(x);
  switch (r.quadrant) {
    case 0:
      return kernel_sin(r.hi, r.lo);
    case 1:
      return kernel_cos(r.hi, r.lo);
    case 2:
      return -kernel_sin(r.hi, r.lo);
    default:
      return -kernel_cos(r.hi, r.lo);
  }
}

double cos(double x) {
  const double ax = abs(x);
  if (!(ax <= kTrigMax)) return kNaN;
  if (ax < kSinTiny) return 1.0;
  const Reduced r = reduce_pio2(x);
  switch (r.quadrant) {
    case 0:
      return kernel_cos(r.hi, r.lo);
    case 1:
      return -kernel_sin(r.hi, r.lo);
    case 2:
      return -kernel_cos(r.hi, r.lo);
    default:
      return kernel_sin(r.hi, r.lo);
  }
}

SinCos<float> sincos(float x) {
  const SinCos<double> d = sincos(static_cast<double>(x));
  return {static_cast<float>(d.sin), static_cast<float>(d.cos)};
}

// ---- sin / cos of degrees (motion scripts) -------------------------------------------
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}  // namespace

SinCos<double> sincos_degrees(double deg) {
  const double k = std::floor(deg / 90.0 + 0.5);  // floor and fmod are exact
  const double r = deg - k * 90.0;
  const double x = r * kDegToRad;
  const double x2 = x * x;
  const double sn =
      x * (1.0 +
           x2 * (-1.0 / 6.0 +
                 x2 * (1.0 / 120.0 +
                       x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0 +
                                                   x2 * (-1.0 / 39916800.0 +
                                                         x2 * (1.0 / 6227020800.0 +
                                                               x2 * (-1.0 / 1307674368000.0))))))));
  const double cs =
      1.0 + x2 * (-1.0 / 2.0 +
                  x2 * (1.0 / 24.0 +
                        x2 * (-1.0 / 720.0 +
                              x2 * (1.0 / 40320.0 + x2 * (-1.0 / 3628800.0 +
                                                          x2 * (1.0 / 479001600.0 +
                                                                x2 * (-1.0 / 87178291200.0)))))));
  double q = std::fmod(k, 4.0);
  if (q < 0) q += 4.0;
  SinCos<double> out{};
  switch (static_cast<int>(q)) {
    case 0:
      out = {sn, cs};
      break;
    case 1:
      out = {cs, -sn};
      break;
    case 2:
      out = {-sn, -cs};
      break;
    default:
      out = {-cs, sn};
      break;
  }
  out.sin += 0.0;  // no negative zeros in the output
  out.cos += 0.0;
  return out;
}

// ---- exp ------------------------------------------------------------------------
namespace {
constexpr double kLn2Hi = 0x1.62e42ffp-1;  // 32 significant bits: k * kLn2Hi exact
constexpr double kLn2Lo = -0x1.718432a1b0e26p-35;
constexpr double kLog2e = 0x1.71547652b82fep+0;
constexpr double kExpOverflow = 0x1.62e42fefa39efp+9;    // ln(DBL_MAX)
constexpr double kExpUnderflow = -0x1.74910d52d3052p+9;  // ln(2^-1075)

// 2^k for -1022 <= k <= 1023, built from its bits.
inline double pow2(int k) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
}
}  // namespace

double exp(double x) {
  if (is_nan(x)) return kNaN;
  if (x > kExpOverflow) return kInf;
  if (x < kExpUnderflow) return 0.0;
  if (abs(x) < 0x1p-54) return 1.0 + x;
  const double fk = round_nearest(x * kLog2e);
  const double hi = x - fk * kLn2Hi;  // exact
  const double lo = fk * kLn2Lo;
  const double r = hi - lo;  // |r| <= ln2/2 + tiny
  // exp(r) = 1 + r + r^2 (1/2! + r/3! + ... + r^12/14!)
  const double q =
      inv_factorial(2) +
      r * (inv_factorial(3) +
           r * (inv_factorial(4) +
                r * (inv_factorial(5) +
                     r * (inv_factorial(6) +
                          r * (inv_factorial(7) +
                               r * (inv_factorial(8) +
                                    r * (inv_factorial(9) +
                                         r * (inv_factorial(10) +
                                              r * (inv_factorial(11) +
                                                   r * (inv_factorial(12) +
                                                        r * (inv_factorial(13) +
                                                             r * inv_factorial(14))))))))))));
  const double y = 1.0 + (r + (r * r * q + ((hi - r) - lo)));  // (hi - r) - lo: r's error
  const int k = static_cast<int>(fk);
  if (k > 1023) return (y * 2.0) * pow2(k - 1);  // only at x close to ln(DBL_MAX)
  if (k >= -1022) return y * pow2(k);
  return (y * pow2(k + 1000)) * pow2(-1000);  // subnormal result: one rounding at the end
}

// ---- atan, atan2, asin, acos -------------------------------------------------------
namespace {
// atan(i/16) = kAtanTable[i-1].hi + .lo
struct DoubleDouble {
  double hi;
  double lo;
};
constexpr DoubleDouble kAtanTable[16] = {
    {0x1.ff55bb72cfdeap-5, -0x1.c934d86d23f1dp-60}, {0x1.fd5ba9aac2f6ep-4, -0x1.cd37686760c17p-59},
    {0x1.7b97b4bce5b02p-3, 0x1.347b0b4f881cap-58},  {0x1.f5b75f92c80ddp-3, 0x1.8ab6e3cf7afbdp-57},
    {0x1.362773707ebccp-2, -0x1.963a544b672d8p-57}, {0x1.6f61941e4def1p-2, -0x1.c63aae6f6e918p-56},
    {0x1.a64eec3cc23fdp-2, -0x1.24dec1b50b7ffp-56}, {0x1.dac670561bb4fp-2, 0x1.a2b7f222f65e2p-56},
    {0x1.0657e94db30d0p-1, -0x1.d5b495f6349e6p-56}, {0x1.1e00babdefeb4p-1, -0x1.928df287a668fp-58},
    {0x1.345f01cce37bbp-1, 0x1.1021137c71102p-55},  {0x1.4978fa3269ee1p-1, 0x1.2419a87f2a458p-56},
    {0x1.5d58987169b18p-1, 0x1.0028e4bc5e7cap-57},  {0x1.700a7c5784634p-1, -0x1.8c34d25aadef6p-56},
    {0x1.819d0b7158a4dp-1, -0x1.bf76229d3b917p-56}, {0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55},
};
constexpr double kPiLo = 0x1.1a62633145c07p-53;      // pi - kPi
constexpr double kHalfPiLo = 0x1.1a62633145c07p-54;  // pi/2 - kHalfPi

// t - t^3/3 + ... - t^11/11 for |t| <= 1/32 minus t (so the caller adds t last).
inline double atan_poly_tail(double t) {
  const double z = t * t;
  return t * z *
         (-1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0 + z * (-1.0 / 11.0)))));
}

// atan(a) for 0 <= a <= 1.
double atan_unit(double a) {
  const int i = static_cast<int>(round_nearest(a * 16.0));  // a*16 exact
  if (i == 0) return a + atan_poly_tail(a);
  const double c = i / 16.0;
  const double t = (a - c) / (1.0 + a * c);  // a - c exact (Sterbenz)
  const DoubleDouble& v = kAtanTable[i - 1];
  return v.hi + (t + (v.lo + atan_poly_tail(t)));
}

// atan(a) for a >= 0 (including +inf).
double atan_positive(double a) {
  if (a <= 1.0) return atan_unit(a);
  return kHalfPi + (kHalfPiLo - atan_unit(1.0 / a));
}
}  // namespace

double atan(double x) {
  if (is_nan(x)) return kNaN;
  if (abs(x) < 0x1p-27) return x;  // keeps the sign of zero, exact for tiny x
  return x < 0.0 ? -atan_positive(-x) : atan_positive(x);
}

double atan2(double y, double x) {
  if (is_nan(x) || is_nan(y)) return kNaN;
  const bool y_neg = std::bit_cast<std::uint64_t>(y) >> 63;
  const bool x_neg = std::bit_cast<std::uint64_t>(x) >> 63;
  const double ay = abs(y);
  const double ax = abs(x);
  double z;  // angle in [0, pi] for the upper half plane
  if (ay == 0.0) {
    z = x_neg ? kPi : 0.0;
  } else if (ax == 0.0) {
    z = kHalfPi;
  } else if (ax == kInf && ay == kInf) {
    z = x_neg ? 3.0 * kPi / 4.0 : kPi / 4.0;
  } else if (ax == kInf) {
    z = x_neg ? kPi : 0.0;
  } else if (ay == kInf) {
    z = kHalfPi;
  } else {
    // First-quadrant angle of (ax, ay), computed from the ratio <= 1 for accuracy.
    double lo;
    double base;
    double a;
    if (ay <= ax) {
      a = atan_unit(ay / ax);
      base = 0.0;
      lo = 0.0;
    } else {
      a = -atan_unit(ax / ay);
      base = kHalfPi;
      lo = kHalfPiLo;
    }
    if (!x_neg) {
      z = base + (lo + a);
    } else {
      // pi - (base + a) = (pi - base) + ((pi_lo - lo) - a)
      z = (kPi - base) + ((kPiLo - lo) - a);
    }
  }
  return y_neg ? -z : z;
}

double asin(double x) {
  if (is_nan(x) || abs(x) > 1.0) return kNaN;
  if (abs(x) < 0x1p-27) return x;
  return atan2(x, std::sqrt((1.0 - x) * (1.0 + x)));
}

double acos(double x) {
  if (is_nan(x) || abs(x) > 1.0) return kNaN;
  return atan2(std::sqrt((1.0 - x) * (1.0 + x)), x);
}

// ---- falloff ------------------------------------------------------------------------
double gaussian_falloff(double distance, double radius) {
  if (!(radius > 0.0) || radius == kInf || !(abs(distance) < radius)) return 0.0;
  const double u = distance / radius;
  return exp(-kGaussianK * (u * u));
}

float gaussian_falloff(float distance, float radius) {
  return static_cast<float>(
      gaussian_falloff(static_cast<double>(distance), static_cast<double>(radius)));
}

}  // namespace imc::base::det
