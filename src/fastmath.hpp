// Branch-free double-precision log, exp, sin and cos for the fast transform. Built from IEEE
// add, multiply, divide and bit operations only, with -ffp-contract=off, so every compiler and
// instruction set (scalar, SSE2, AVX2, AVX-512) gives the same bits. Accuracy ~1e-14 relative on
// the ranges used (tests/runtime/test_fastmath.cpp measures it). Not installed.
//
// Each function is written once, as a template over its lane type: double (the reference, and
// what compilers auto-vectorise) or, with GCC, Pack<K>: K vectors of 8 doubles whose every
// operation is issued for all K vectors in turn. A Pack computes exactly the double operations
// lane by lane; it only interleaves K independent polynomial chains in the instruction stream,
// so that the out-of-order core has independent work beside each chain's long latency.
#pragma once

#include <cstdint>
#include <cstring>

#include "common/constants.hpp"

#if defined(__GNUC__)
#define ENTRAIN_FM_INLINE __attribute__((always_inline)) inline
#else
#define ENTRAIN_FM_INLINE inline
#endif

namespace entrain::detail::fast {

ENTRAIN_FM_INLINE double from_bits(uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}
ENTRAIN_FM_INLINE uint64_t to_bits(double d) {
  uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}
ENTRAIN_FM_INLINE double select(bool m, double a, double b) { return m ? a : b; }

#if defined(__GNUC__) && !defined(__clang__)
#define ENTRAIN_FAST_PACKS 1
// The packs live only inside always-inlined code, so the ABI of passing 64-byte vectors
// (which GCC notes when AVX-512 is not enabled for the file; -Wno-psabi on entrain_warnings)
// never applies.
typedef double V8d __attribute__((vector_size(64)));
typedef uint64_t V8u __attribute__((vector_size(64)));
typedef int64_t V8m __attribute__((vector_size(64)));  // comparison results: 0 or -1 per lane

ENTRAIN_FM_INLINE V8d splat8(double c) { return V8d{c, c, c, c, c, c, c, c}; }
ENTRAIN_FM_INLINE V8u splat8u(uint64_t c) { return V8u{c, c, c, c, c, c, c, c}; }

template <int K>
struct Pack {  // K x 8 doubles
  V8d v[K];
  Pack() = default;
  ENTRAIN_FM_INLINE explicit Pack(double c) {
    for (int i = 0; i < K; ++i) v[i] = splat8(c);
  }
  ENTRAIN_FM_INLINE static Pack load(const double* p) {
    Pack r;
    std::memcpy(r.v, p, sizeof r.v);
    return r;
  }
  ENTRAIN_FM_INLINE void store(double* p) const { std::memcpy(p, v, sizeof v); }
};
template <int K>
struct PackU {  // K x 8 uint64
  V8u v[K];
  ENTRAIN_FM_INLINE static PackU load(const uint64_t* p) {
    PackU r;
    std::memcpy(r.v, p, sizeof r.v);
    return r;
  }
};
template <int K>
struct PackM {
  V8m v[K];
};

#define ENTRAIN_PACK_LOOP for (int i = 0; i < K; ++i)
#define ENTRAIN_PACK_ARITH(op)                                                       \
  template <int K>                                                                   \
  ENTRAIN_FM_INLINE Pack<K> operator op(const Pack<K>& a, const Pack<K>& b) {        \
    Pack<K> r;                                                                       \
    ENTRAIN_PACK_LOOP r.v[i] = a.v[i] op b.v[i];                                     \
    return r;                                                                        \
  }                                                                                  \
  template <int K>                                                                   \
  ENTRAIN_FM_INLINE Pack<K> operator op(const Pack<K>& a, double b) {                \
    Pack<K> r;                                                                       \
    const V8d c = splat8(b);                                                         \
    ENTRAIN_PACK_LOOP r.v[i] = a.v[i] op c;                                          \
    return r;                                                                        \
  }                                                                                  \
  template <int K>                                                                   \
  ENTRAIN_FM_INLINE Pack<K> operator op(double a, const Pack<K>& b) {                \
    Pack<K> r;                                                                       \
    const V8d c = splat8(a);                                                         \
    ENTRAIN_PACK_LOOP r.v[i] = c op b.v[i];                                          \
    return r;                                                                        \
  }
ENTRAIN_PACK_ARITH(+)
ENTRAIN_PACK_ARITH(-)
ENTRAIN_PACK_ARITH(*)
ENTRAIN_PACK_ARITH(/)
#undef ENTRAIN_PACK_ARITH
template <int K>
ENTRAIN_FM_INLINE Pack<K> operator-(const Pack<K>& a) {
  Pack<K> r;
  ENTRAIN_PACK_LOOP r.v[i] = -a.v[i];
  return r;
}
#define ENTRAIN_PACK_CMP(op)                                                         \
  template <int K>                                                                   \
  ENTRAIN_FM_INLINE PackM<K> operator op(const Pack<K>& a, double b) {               \
    PackM<K> r;                                                                      \
    const V8d c = splat8(b);                                                         \
    ENTRAIN_PACK_LOOP r.v[i] = a.v[i] op c;                                          \
    return r;                                                                        \
  }
ENTRAIN_PACK_CMP(<)
ENTRAIN_PACK_CMP(>)
#undef ENTRAIN_PACK_CMP
template <int K>
ENTRAIN_FM_INLINE Pack<K> select(const PackM<K>& m, const Pack<K>& a, const Pack<K>& b) {
  Pack<K> r;
  ENTRAIN_PACK_LOOP r.v[i] = m.v[i] ? a.v[i] : b.v[i];
  return r;
}
template <int K>
ENTRAIN_FM_INLINE PackU<K> to_bits(const Pack<K>& a) {
  PackU<K> r;
  ENTRAIN_PACK_LOOP r.v[i] = (V8u)a.v[i];  // bit reinterpretation
  return r;
}
template <int K>
ENTRAIN_FM_INLINE Pack<K> from_bits(const PackU<K>& a) {
  Pack<K> r;
  ENTRAIN_PACK_LOOP r.v[i] = (V8d)a.v[i];
  return r;
}
#define ENTRAIN_PACKU_OP(op)                                                         \
  template <int K>                                                                   \
  ENTRAIN_FM_INLINE PackU<K> operator op(const PackU<K>& a, uint64_t b) {            \
    PackU<K> r;                                                                      \
    const V8u c = splat8u(b);                                                        \
    ENTRAIN_PACK_LOOP r.v[i] = a.v[i] op c;                                          \
    return r;                                                                        \
  }
ENTRAIN_PACKU_OP(&)
ENTRAIN_PACKU_OP(|)
ENTRAIN_PACKU_OP(+)
#undef ENTRAIN_PACKU_OP
template <int K>
ENTRAIN_FM_INLINE PackU<K> operator>>(const PackU<K>& a, int s) {
  PackU<K> r;
  ENTRAIN_PACK_LOOP r.v[i] = a.v[i] >> s;
  return r;
}
template <int K>
ENTRAIN_FM_INLINE PackU<K> operator<<(const PackU<K>& a, int s) {
  PackU<K> r;
  ENTRAIN_PACK_LOOP r.v[i] = a.v[i] << s;
  return r;
}
template <int K>
ENTRAIN_FM_INLINE PackM<K> operator!=(const PackU<K>& a, uint64_t b) {
  PackM<K> r;
  const V8u c = splat8u(b);
  ENTRAIN_PACK_LOOP r.v[i] = a.v[i] != c;
  return r;
}
#undef ENTRAIN_PACK_LOOP
#endif

constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm split of ln 2
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrt2 = 1.41421356237309504880;

// ln x for positive normal x (the sampler feeds uniforms in (0, 1)).
template <class T>
ENTRAIN_FM_INLINE T log_t(const T& x) {
  const auto b = to_bits(x);
  // Biased exponent as a double without an int64 -> double conversion (none in AVX2): the
  // exponent bits placed in the mantissa of 2^52, minus 2^52.
  const T e0 = from_bits(((b >> 52) & 0x7ffULL) | 0x4330000000000000ULL) - (4503599627370496.0 + 1023.0);
  T m = from_bits((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  const auto big = m > kSqrt2;
  m = select(big, 0.5 * m, m);                  // [sqrt(1/2), sqrt(2))
  const T e = select(big, e0 + 1.0, e0);
  // ln m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.1716: odd series to s^17 (truncation
  // 2 s^19 / 19 < 3e-16).
  const T s = (m - 1.0) / (m + 1.0);
  const T z = s * s;
  T p = T(1.0 / 17.0);
  p = p * z + 1.0 / 15.0;
  p = p * z + 1.0 / 13.0;
  p = p * z + 1.0 / 11.0;
  p = p * z + 1.0 / 9.0;
  p = p * z + 1.0 / 7.0;
  p = p * z + 1.0 / 5.0;
  p = p * z + 1.0 / 3.0;
  const T lnm = 2.0 * s + 2.0 * s * z * p;
  return e * kLn2Hi + (e * kLn2Lo + lnm);
}

// e^x, clamped to [-708, 709] (finite, normal results).
template <class T>
ENTRAIN_FM_INLINE T exp_t(T x) {
  x = select(x < -708.0, T(-708.0), x);
  x = select(x > 709.0, T(709.0), x);
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52: rounds to an integer
  const T t = x * 1.44269504088896340736 + kShift;
  const T k = t - kShift;
  const auto kb = to_bits(t);                 // low bits hold k (two's complement)
  const T r = (x - k * kLn2Hi) - k * kLn2Lo;  // |r| <= ln2/2
  // Taylor to r^11: truncation r^12/12! < 7e-15 relative.
  T p = T(1.0 / 39916800.0);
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
  const T scale = from_bits((kb + 1023) << 52);
  return p * scale;
}

// sin y and cos y for |y| <= pi/4: Taylor to y^15 / y^16 (truncation < 5e-17).
template <class T>
ENTRAIN_FM_INLINE void sincos_quarter_pi_t(const T& y, T& s, T& c) {
  const T z = y * y;
  T p = T(-1.0 / 1307674368000.0);
  p = p * z + 1.0 / 6227020800.0;
  p = p * z - 1.0 / 39916800.0;
  p = p * z + 1.0 / 362880.0;
  p = p * z - 1.0 / 5040.0;
  p = p * z + 1.0 / 120.0;
  p = p * z - 1.0 / 6.0;
  s = y + y * z * p;
  T q = T(1.0 / 20922789888000.0);
  q = q * z - 1.0 / 87178291200.0;
  q = q * z + 1.0 / 479001600.0;
  q = q * z - 1.0 / 3628800.0;
  q = q * z + 1.0 / 40320.0;
  q = q * z - 1.0 / 720.0;
  q = q * z + 1.0 / 24.0;
  q = q * z - 0.5;
  c = 1.0 + z * q;
}

// pi/2 and pi/4: scaling by a power of two is exact, so these are the doubles nearest to them.
constexpr double kHalfPi = 0.5 * common::kPi;
constexpr double kQuarterPi = 0.25 * common::kPi;
static_assert(kHalfPi == 1.57079632679489661923 && kQuarterPi == 0.78539816339744830962,
              "pi/2 and pi/4 as the nearest doubles");

// sin x and cos x for |x| <= pi/2: |x| > pi/4 uses the complement pi/2 - |x| (exact by
// Sterbenz), so small angles keep their relative accuracy.
template <class T>
ENTRAIN_FM_INLINE void sincos_half_pi_t(const T& x, T& s, T& c) {
  const auto neg = x < 0.0;
  const T ax = select(neg, -x, x);
  const auto big = ax > kQuarterPi;
  const T y = select(big, kHalfPi - ax, ax);
  T sy, cy;
  sincos_quarter_pi_t(y, sy, cy);
  const T sa = select(big, cy, sy);
  c = select(big, sy, cy);
  s = select(neg, -sa, sa);
}

// The sampler's 32-bit uniform (x + 1/2) 2^-32 for a word x < 2^32 held in a 64-bit lane, equal
// to (double(x) + 0.5) * 2^-32: 2^52 + x from the bits, minus 2^52 - 1/2, is exact. No integer
// to double conversion, which AVX2 lacks for 64-bit lanes.
template <class U>
ENTRAIN_FM_INLINE auto uniform32_t(const U& x) {
  return (from_bits(x | 0x4330000000000000ULL) - 4503599627370495.5) * 0x1p-32;
}

// sincos_2pi(uniform32(x)) from the word itself, bit for bit: with t = 4u = (x + 1/2) 2^-30 the
// quadrant int(t) is x >> 30 and t - int(t) is ((x mod 2^30) + 1/2) 2^-30, both exact. Keeps
// the loop in 64-bit lanes (no int lanes, which would halve the vector width of the rest).
template <class U, class T>
ENTRAIN_FM_INLINE void sincos_2pi_word_t(const U& x, T& s, T& c) {
  const auto k = x >> 30;
  const T f = (from_bits((x & 0x3fffffffULL) | 0x4330000000000000ULL) - 4503599627370495.5) * 0x1p-30;
  const auto sw = f > 0.5;
  const T g = select(sw, 1.0 - f, f);
  T sy, cy;
  sincos_quarter_pi_t(g * kHalfPi, sy, cy);
  const T st = select(sw, cy, sy);
  const T ct = select(sw, sy, cy);
  // k quarter turns: odd k swaps (s, c) -> (c, -s), k >= 2 negates both; the same negations
  // as sincos_2pi's table.
  const auto odd = (k & 1ULL) != 0ULL, half = (k & 2ULL) != 0ULL;
  const T s1 = select(odd, ct, st), c1 = select(odd, -st, ct);
  s = select(half, -s1, s1);
  c = select(half, -c1, c1);
}

// The double forms (tests, the scalar loops, compilers without packs).
ENTRAIN_FM_INLINE double log(double x) { return log_t(x); }
ENTRAIN_FM_INLINE double exp(double x) { return exp_t(x); }
ENTRAIN_FM_INLINE void sincos_quarter_pi(double y, double& s, double& c) { sincos_quarter_pi_t(y, s, c); }
ENTRAIN_FM_INLINE void sincos_half_pi(double x, double& s, double& c) { sincos_half_pi_t(x, s, c); }
ENTRAIN_FM_INLINE double uniform32(uint64_t x) { return uniform32_t(x); }
ENTRAIN_FM_INLINE void sincos_2pi_word(uint64_t x, double& s, double& c) { sincos_2pi_word_t(x, s, c); }

// sin(2 pi u) and cos(2 pi u) for u in [0, 1), the Box-Muller angle. The reduction is exact:
// 4u = k + f with quadrant k and f in [0, 1); the octant folds f to 1 - f. The definition the
// sampler's sincos_2pi_word reproduces (tested bit for bit).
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

}  // namespace entrain::detail::fast
