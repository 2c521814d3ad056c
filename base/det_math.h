// Deterministic transcendental functions for the replicated path (DESIGN.md §4 rule 3):
// sin, cos, sincos, exp, atan, atan2, asin, acos and sqrt built only from IEEE + - * /
// and sqrt (no libm, no fma), so every compiler, libc and -O level gives the same bits.
// Pure functions, no state, thread-safe. On the replicated path (mesh/ operations) and
// in the motion scripts of imc-tracksim (sincos_degrees), the one place for both.
// Accuracy (asserted in tests/base/det_math_test.cpp): see docs/mesh_files.md §1.
#pragma once

#include <cmath>

namespace imc::base::det {

// Exactly the doubles nearest to the constants (not computed at run time).
inline constexpr double kPi = 0x1.921fb54442d18p+1;
inline constexpr double kHalfPi = 0x1.921fb54442d18p+0;
inline constexpr double kTwoPi = 0x1.921fb54442d18p+2;

template <class T>
struct SinCos {
  T sin;
  T cos;
};

// sin/cos: Cody-Waite reduction by pi/2 with a three-part constant (exact for
// |x| < 2^20 * pi/2), then Taylor polynomials on [-pi/4, pi/4] in Horner form.
// Within 1 ulp of the true value for |x| <= 1e6; for 1e6 < |x| <= 2^52 still
// deterministic but the absolute error grows like |x| * 2^-73 per unit of n;
// |x| > 2^52, +-inf and NaN give NaN (a quiet NaN with fixed bits).
double sin(double x);
double cos(double x);
SinCos<double> sincos(double x);

// sin and cos of `deg` degrees, for motion scripts (angles that people write): whole
// quadrants are removed in degrees, exactly, so multiples of 90 give exact 0 and +-1,
// then Taylor polynomials to x^15 (sin) and x^14 (cos) on [-pi/4, pi/4]. No negative
// zeros. Its bits define the replies of every tracksim script and the captures made
// from them, so it keeps its own polynomials (sincos's differ in the last bit for about
// one angle in five).
SinCos<double> sincos_degrees(double deg);

// exp: k = round(x / ln 2), two-part ln 2, Taylor polynomial of degree 14 on
// |r| <= ln2/2, exact scaling by 2^k. Within 1 ulp for normal results;
// x > 709.78 gives +inf, x < -745.14 gives +0, NaN gives NaN.
double exp(double x);

// atan: reduced to |x| <= 1 by 1/x, then to |t| <= 1/32 around the 17 points i/16
// (atan(i/16) as double-double constants), Taylor polynomial to t^11.
double atan(double x);
// atan2 follows IEEE 754 / C99 Annex F for zeros, infinities and signs; NaN in -> NaN.
double atan2(double y, double x);
// asin/acos via atan2 and sqrt((1-x)(1+x)); |x| > 1 or NaN gives NaN.
double asin(double x);
double acos(double x);

// std::sqrt is correctly rounded by IEEE 754 on every platform, so it is wrapped.
inline double sqrt(double x) {
  return std::sqrt(x);
}

// float versions: computed in double, rounded once to float.
inline float sin(float x) {
  return static_cast<float>(sin(static_cast<double>(x)));
}
inline float cos(float x) {
  return static_cast<float>(cos(static_cast<double>(x)));
}
SinCos<float> sincos(float x);
inline float exp(float x) {
  return static_cast<float>(exp(static_cast<double>(x)));
}
inline float atan(float x) {
  return static_cast<float>(atan(static_cast<double>(x)));
}
inline float atan2(float y, float x) {
  return static_cast<float>(atan2(static_cast<double>(y), static_cast<double>(x)));
}
inline float asin(float x) {
  return static_cast<float>(asin(static_cast<double>(x)));
}
inline float acos(float x) {
  return static_cast<float>(acos(static_cast<double>(x)));
}
inline float sqrt(float x) {
  return std::sqrt(x);
}

// The falloff the drag, sculpt, landscape and paint tools weight vertices with:
// exp(-k (d/r)^2) with k = kGaussianK = 4.5, i.e. a Gaussian whose standard deviation
// is r/3, so the weight is 1 at d = 0 and exp(-4.5) = 0.0111 at d = r. Returns 0 for
// d >= r (the selection radius is a hard limit) and for r <= 0 or non-finite input.
inline constexpr double kGaussianK = 4.5;
double gaussian_falloff(double distance, double radius);
float gaussian_falloff(float distance, float radius);

}  // namespace imc::base::det
