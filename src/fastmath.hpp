// Branch-free double-precision log, exp, sin and cos for the fast transform. Built from IEEE
// add, multiply, divide and bit operations only, with -ffp-contract=off, so every compiler and
// instruction set (scalar, SSE2, AVX2, AVX-512) gives the same bits. Accuracy ~1e-14 relative on
// the ranges used (tests/runtime/test_fastmath.cpp measures it). Not installed.
#pragma once

#include <cstdint>
#include <cstring>

namespace entrain::detail::fast {

inline double from_bits(uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}
inline uint64_t to_bits(double d) {
  uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm split of ln 2
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrt2 = 1.41421356237309504880;

// ln x for positive normal x (the sampler feeds uniforms in (0, 1)).
inline double log(double x) {
  const uint64_t b = to_bits(x);
  // Biased exponent as a double without an int64 -> double conversion (none in AVX2): the
  // exponent bits placed in the mantissa of 2^52, minus 2^52.
  const double e0 = from_bits(0x4330000000000000ULL | ((b >> 52) & 0x7ff)) - (4503599627370496.0 + 1023.0);
  double m = from_bits((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  const bool big = m > kSqrt2;
  m = big ? 0.5 * m : m;                        // [sqrt(1/2), sqrt(2))
  const double e = big ? e0 + 1.0 : e0;
  // ln m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716: odd series to s^19.
  const double s = (m - 1.0) / (m + 1.0);
  const double z = s * s;
  double p = 1.0 / 19.0;
  p = p * z + 1.0 / 17.0;
  p = p * z + 1.0 / 15.0;
  p = p * z + 1.0 / 13.0;
  p = p * z + 1.0 / 11.0;
  p = p * z + 1.0 / 9.0;
  p = p * z + 1.0 / 7.0;
  p = p * z + 1.0 / 5.0;
  p = p * z + 1.0 / 3.0;
  const double lnm = 2.0 * s + 2.0 * s * z * p;
  return e * kLn2Hi + (e * kLn2Lo + lnm);
}

// e^x, clamped to [-708, 709] (finite, normal results).
inline double exp(double x) {
  x = x < -708.0 ? -708.0 : x;
  x = x > 709.0 ? 709.0 : x;
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52: rounds to an integer
  const double t = x * 1.44269504088896340736 + kShift;
  const double k = t - kShift;
  const uint64_t kb = to_bits(t);                  // low bits hold k (two's complement)
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;  // |r| <= ln2/2
  // Taylor to r^12: truncation < 1e-15 relative.
  double p = 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k with k in [-1022, 1023]: the exponent field is k + 1023.
  const double scale = from_bits((kb + 1023) << 52);
  return p * scale;
}

// sin x and cos x for |x| <= pi/2: Taylor to x^21 / x^22 (truncation < 3e-16).
inline double sin_half_pi(double x) {
  const double z = x * x;
  double p = 1.0 / 51090942171709440000.0;  // 1/21!
  p = p * z - 1.0 / 121645100408832000.0;
  p = p * z + 1.0 / 355687428096000.0;
  p = p * z - 1.0 / 1307674368000.0;
  p = p * z + 1.0 / 6227020800.0;
  p = p * z - 1.0 / 39916800.0;
  p = p * z + 1.0 / 362880.0;
  p = p * z - 1.0 / 5040.0;
  p = p * z + 1.0 / 120.0;
  p = p * z - 1.0 / 6.0;
  return x + x * z * p;
}
inline double cos_half_pi(double x) {
  const double z = x * x;
  double p = -1.0 / 1124000727777607680000.0;  // -1/22!
  p = p * z + 1.0 / 2432902008176640000.0;
  p = p * z - 1.0 / 6402373705728000.0;
  p = p * z + 1.0 / 20922789888000.0;
  p = p * z - 1.0 / 87178291200.0;
  p = p * z + 1.0 / 479001600.0;
  p = p * z - 1.0 / 3628800.0;
  p = p * z + 1.0 / 40320.0;
  p = p * z - 1.0 / 720.0;
  p = p * z + 1.0 / 24.0;
  p = p * z - 0.5;
  return 1.0 + z * p;
}

// cos(2 pi u) and sin(2 pi u) for u in [0, 1), the Box-Muller angle.
inline void sincos_2pi(double u, double& s, double& c) {
  constexpr double kPi = 3.14159265358979323846;
  // 2 pi u = pi + phi, phi = 2 pi (u - 1/2) in [-pi, pi): cos = -cos(phi), sin = -sin(phi).
  const double phi = 2.0 * kPi * (u - 0.5);
  const bool fold = phi > 0.5 * kPi || phi < -0.5 * kPi;
  const double half = phi < 0.0 ? -kPi : kPi;
  const double x = fold ? half - phi : phi;  // cos(phi) = -cos(x), sin(phi) = sin(x) when folded
  const double sx = sin_half_pi(x);
  const double cx = cos_half_pi(x);
  s = -sx;
  c = fold ? cx : -cx;
}

}  // namespace entrain::detail::fast
