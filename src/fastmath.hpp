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
  // ln m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716: odd series to s^17 (truncation
  // 2 s^19 / 19 < 3e-16).
  const double s = (m - 1.0) / (m + 1.0);
  const double z = s * s;
  double p = 1.0 / 17.0;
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
  // Taylor to r^11: truncation r^12/12! < 7e-15 relative.
  double p = 1.0 / 39916800.0;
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

// sin y and cos y for |y| <= pi/4: Taylor to y^15 / y^16 (truncation < 5e-17).
inline void sincos_quarter_pi(double y, double& s, double& c) {
  const double z = y * y;
  double p = -1.0 / 1307674368000.0;
  p = p * z + 1.0 / 6227020800.0;
  p = p * z - 1.0 / 39916800.0;
  p = p * z + 1.0 / 362880.0;
  p = p * z - 1.0 / 5040.0;
  p = p * z + 1.0 / 120.0;
  p = p * z - 1.0 / 6.0;
  s = y + y * z * p;
  double q = 1.0 / 20922789888000.0;
  q = q * z - 1.0 / 87178291200.0;
  q = q * z + 1.0 / 479001600.0;
  q = q * z - 1.0 / 3628800.0;
  q = q * z + 1.0 / 40320.0;
  q = q * z - 1.0 / 720.0;
  q = q * z + 1.0 / 24.0;
  q = q * z - 0.5;
  c = 1.0 + z * q;
}

constexpr double kHalfPi = 1.57079632679489661923;
constexpr double kQuarterPi = 0.78539816339744830962;

// sin x and cos x for |x| <= pi/2: |x| > pi/4 uses the complement pi/2 - |x| (exact by
// Sterbenz), so small angles keep their relative accuracy.
inline void sincos_half_pi(double x, double& s, double& c) {
  const double ax = x < 0.0 ? -x : x;
  const bool big = ax > kQuarterPi;
  const double y = big ? kHalfPi - ax : ax;
  double sy, cy;
  sincos_quarter_pi(y, sy, cy);
  const double sa = big ? cy : sy;
  c = big ? sy : cy;
  s = x < 0.0 ? -sa : sa;
}

// sin(2 pi u) and cos(2 pi u) for u in [0, 1), the Box-Muller angle. The reduction is exact:
// 4u = k + f with quadrant k and f in [0, 1); the octant folds f to 1 - f.
inline void sincos_2pi(double u, double& s, double& c) {
  const double t = 4.0 * u;
  const int k = int(t);                 // 0..3, u >= 0
  const double f = t - double(k);       // exact
  const bool sw = f > 0.5;
  const double g = sw ? 1.0 - f : f;    // exact, in [0, 1/2]
  double sy, cy;
  sincos_quarter_pi(g * kHalfPi, sy, cy);
  const double st = sw ? cy : sy;       // sin and cos of f pi/2
  const double ct = sw ? sy : cy;
  // Rotate by k quarter turns.
  s = k == 0 ? st : (k == 1 ? ct : (k == 2 ? -st : -ct));
  c = k == 0 ? ct : (k == 1 ? -st : (k == 2 ? -ct : st));
}

// The sampler's 32-bit uniform (x + 1/2) 2^-32 for a word x < 2^32 held in a 64-bit lane, equal
// to (double(x) + 0.5) * 2^-32: 2^52 + x from the bits, minus 2^52 - 1/2, is exact. No integer
// to double conversion, which AVX2 lacks for 64-bit lanes.
inline double uniform32(uint64_t x) {
  return (from_bits(0x4330000000000000ULL | x) - 4503599627370495.5) * 0x1p-32;
}

// sincos_2pi(uniform32(x)) from the word itself, bit for bit: with t = 4u = (x + 1/2) 2^-30 the
// quadrant int(t) is x >> 30 and t - int(t) is ((x mod 2^30) + 1/2) 2^-30, both exact. Keeps
// the loop in 64-bit lanes (no int lanes, which would halve the vector width of the rest).
inline void sincos_2pi_word(uint64_t x, double& s, double& c) {
  const uint64_t k = x >> 30;
  const double f = (from_bits(0x4330000000000000ULL | (x & 0x3fffffffULL)) - 4503599627370495.5) * 0x1p-30;
  const bool sw = f > 0.5;
  const double g = sw ? 1.0 - f : f;
  double sy, cy;
  sincos_quarter_pi(g * kHalfPi, sy, cy);
  const double st = sw ? cy : sy;
  const double ct = sw ? sy : cy;
  // k quarter turns: odd k swaps (s, c) -> (c, -s), k >= 2 negates both; the same negations
  // as sincos_2pi's table.
  const bool odd = (k & 1) != 0, half = (k & 2) != 0;
  const double s1 = odd ? ct : st, c1 = odd ? -st : ct;
  s = half ? -s1 : s1;
  c = half ? -c1 : c1;
}

}  // namespace entrain::detail::fast
