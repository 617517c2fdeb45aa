// Counter-based sampling (Random123 Philox4x32-10). Each element's draws depend only on
// (seed, purpose) as the key and (id, step, draw) as the counter, with a fixed number of Philox
// blocks per sample and no rejection, so results do not depend on batch split or threads.
#include "src/sampler.hpp"

#include <Random123/philox.h>

#include <cmath>
#include <limits>

#include "src/fastmath.hpp"
#include "src/philox.hpp"
#include "src/physics.hpp"

namespace entrain::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kBlock = 256;  // elements gathered per kernel call (a multiple of 16)

inline philox4x32_ctr_t philox(uint32_t seed, uint32_t purpose, uint64_t id, uint32_t step,
                               uint32_t draw) {
  philox4x32_ctr_t c = {{uint32_t(id), uint32_t(id >> 32), step, draw}};
  philox4x32_key_t k = {{seed, purpose}};
  return philox4x32_R(10, c, k);
}

// 53-bit uniform in (0, 1) from two words: never 0 (log) and never 1.
inline double u53(uint32_t lo, uint32_t hi) {
  const uint64_t x = (uint64_t(hi) << 21) ^ (uint64_t(lo) >> 11);
  return (double(x) + 0.5) * 0x1p-53;
}

constexpr double kHalfPi = 0.5 * kPi;

// Launch vector from speed V, alpha, beta with tan(alpha) = w/u, tan(beta) = v/u, |(u,v,w)| = V.
// Written with sines and cosines so that alpha = 90 deg (clamped) gives a vertical launch.
inline void compose(double V, double ca, double sa, double cb, double sb, double& u, double& v,
                    double& w) {
  const double inv = V / std::sqrt(cb * cb + ca * ca * (sb * sb));
  u = ca * cb * inv;
  v = ca * sb * inv;
  w = sa * cb * inv;
}

inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Per-element lognormal speed parameters (docs/scheme-format.md, "Conversions").
inline void speed_params(const LaunchSetup& s, double u_star, double& median, double& sigma) {
  const entrain_material_params& p = s.p;
  if (s.model == ENTRAIN_LAUNCH_SPEED_3P3_USTAR) {
    median = 3.3 * u_star;
    sigma = 0.0;
    return;
  }
  switch (p.speed_rule) {
    case 0:
      median = p.speed_median_a_m_s + p.speed_median_b * u_star;
      sigma = p.speed_sigma_ln;
      return;
    case 1: {  // mean = a + b u*, constant std
      const double mean = p.speed_a_m_s + p.speed_b * u_star;
      const double c = p.speed_std_m_s / mean;
      sigma = std::sqrt(std::log1p(c * c));
      median = mean / std::sqrt(1.0 + c * c);
      return;
    }
    default: {  // median = a + b u*, constant std: q (q - 1) = (S/m)^2
      median = p.speed_a_m_s + p.speed_b * u_star;
      const double r = p.speed_std_m_s / median;
      const double q = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * r * r));
      sigma = std::sqrt(std::log(q));
      return;
    }
  }
}

#if defined(__GNUC__)
#define ENTRAIN_INLINE __attribute__((always_inline)) inline
// Inlined into the kernel of each instruction set, whose target the lambda does not inherit.
#define ENTRAIN_LAMBDA_INLINE __attribute__((always_inline))
#else
#define ENTRAIN_INLINE inline
#define ENTRAIN_LAMBDA_INLINE
#endif

constexpr double kInvLn2 = 1.4426950408889634;  // 1 / ln 2

// The draws of one element under the version 2 shapes (docs/scheme-format.md, "Sampling
// draws"). Four uniforms u1..u4 (M::in(0..3)): radii -2 ln u1, -2 ln u3 and angles 2 pi u2,
// 2 pi u4 of two Box-Muller pairs A and B, and the exponential variates E = -ln u1, -ln u3 a
// Weibull takes (X = scale E^(1/k)). Each variate uses its own uniforms, so speed, alpha and
// beta stay independent:
//   Weibull speed, lognormal alpha: speed E(u1); alpha, beta the normals of pair B.
//   lognormal speed, Weibull alpha: speed, beta the normals of pair A; alpha E(u3).
//   both Weibull: speed E(u1), alpha E(u3), beta the normal sqrt(-2 ln u2) cos(2 pi u4).
// Gives V, alpha and beta (clamped as in version 1); the same operations for both transforms,
// with M's log, exp and Box-Muller angle.
template <bool SW, bool AW, class M>
ENTRAIN_INLINE void forms_draws(const LaunchSetup& s, const M& m, double median, double sigma,
                                double& V, double& al, double& be) {
  const entrain_material_params& p = s.p;
  const double rA2 = -2.0 * m.log(m.uniform(0));
  const double rB2 = -2.0 * m.log(m.uniform(2));
  double z_speed = 0.0, z_alpha = 0.0, z_beta;
  if constexpr (SW && AW) {
    double sB, cB;
    m.sincos_2pi(3, sB, cB);
    z_beta = std::sqrt(-2.0 * m.log(m.uniform(1))) * cB;
  } else if constexpr (SW) {
    double sB, cB;
    m.sincos_2pi(3, sB, cB);
    const double rB = std::sqrt(rB2);
    z_alpha = rB * sB;
    z_beta = rB * cB;
  } else {
    double sA, cA;
    m.sincos_2pi(1, sA, cA);
    const double rA = std::sqrt(rA2);
    z_speed = rA * cA;
    z_beta = rA * sA;
  }
  if constexpr (SW)
    V = median * m.exp(m.log(0.5 * rA2 * kInvLn2) / p.speed_weibull_k);  // median (E / ln 2)^(1/k)
  else
    V = median * m.exp(sigma * z_speed);
  double a;
  if constexpr (AW)
    a = p.alpha_weibull_scale_rad * m.exp(m.log(0.5 * rB2) / p.alpha_weibull_k);
  else
    a = p.alpha_median_rad * m.exp(p.alpha_sigma_ln * z_alpha);
  al = a < 0.0 ? 0.0 : (a > kHalfPi ? kHalfPi : a);
  const double b = p.beta_mean_rad + p.beta_std_rad * z_beta;
  be = b < -kHalfPi ? -kHalfPi : (b > kHalfPi ? kHalfPi : b);
}

// forms_draws' uniforms and functions for the exact transform: 53-bit uniforms, libm. (The
// fast transform runs the same mapping in passes: forms_passes.)
struct ExactDraws {
  double u[4];
  double uniform(int i) const { return u[i]; }
  static double log(double x) { return std::log(x); }
  static double exp(double x) { return std::exp(x); }
  void sincos_2pi(int i, double& s, double& c) const {
    s = std::sin(2.0 * kPi * u[i]);
    c = std::cos(2.0 * kPi * u[i]);
  }
};

// The exact transform under the version 2 shapes.
template <bool SW, bool AW>
void launch_exact_forms(const LaunchSetup& s, size_t n, const uint64_t* id, const double* median,
                        const double* sigma, double* u, double* v, double* w) {
  for (size_t i = 0; i < n; ++i) {
    const philox4x32_ctr_t a = philox(s.seed, s.purpose, id[i], s.step, 0);
    const philox4x32_ctr_t b = philox(s.seed, s.purpose, id[i], s.step, 1);
    const ExactDraws m{{u53(a.v[0], a.v[1]), u53(a.v[2], a.v[3]), u53(b.v[0], b.v[1]), u53(b.v[2], b.v[3])}};
    double V, al, be;
    forms_draws<SW, AW>(s, m, median[i], sigma[i], V, al, be);
    compose(V, std::cos(al), std::sin(al), std::cos(be), std::sin(be), u[i], v[i], w[i]);
  }
}

void launch_exact(const LaunchSetup& s, size_t n, const uint64_t* id, const double* median,
                  const double* sigma, double* u, double* v, double* w) {
  if (s.speed_weibull || s.alpha_weibull) {
    if (s.speed_weibull && s.alpha_weibull) return launch_exact_forms<true, true>(s, n, id, median, sigma, u, v, w);
    if (s.speed_weibull) return launch_exact_forms<true, false>(s, n, id, median, sigma, u, v, w);
    return launch_exact_forms<false, true>(s, n, id, median, sigma, u, v, w);
  }
  const entrain_material_params& p = s.p;
  for (size_t i = 0; i < n; ++i) {
    const philox4x32_ctr_t a = philox(s.seed, s.purpose, id[i], s.step, 0);
    const philox4x32_ctr_t b = philox(s.seed, s.purpose, id[i], s.step, 1);
    const double u1 = u53(a.v[0], a.v[1]), u2 = u53(a.v[2], a.v[3]);
    const double u3 = u53(b.v[0], b.v[1]), u4 = u53(b.v[2], b.v[3]);
    // Box-Muller, both normals of the first pair used, one of the second: 3 normals, 2 blocks.
    const double r1 = std::sqrt(-2.0 * std::log(u1));
    const double r2 = std::sqrt(-2.0 * std::log(u3));
    const double z0 = r1 * std::cos(2.0 * kPi * u2);
    const double z1 = r1 * std::sin(2.0 * kPi * u2);
    const double z2 = r2 * std::cos(2.0 * kPi * u4);
    const double V = median[i] * std::exp(sigma[i] * z0);
    const double al = clamp(p.alpha_median_rad * std::exp(p.alpha_sigma_ln * z1), 0.0, kHalfPi);
    const double be = clamp(p.beta_mean_rad + p.beta_std_rad * z2, -kHalfPi, kHalfPi);
    compose(V, std::cos(al), std::sin(al), std::cos(be), std::sin(be), u[i], v[i], w[i]);
  }
}

// The simd hints are GCC's; clang vectorises on its own judgement (and warns when a hint fails).
#if defined(__GNUC__) && !defined(__clang__)
#define ENTRAIN_SIMD _Pragma("omp simd")
#define ENTRAIN_SIMD_SUM_NB _Pragma("omp simd reduction(+ : nb)")
#define ENTRAIN_SIMD_SPAN _Pragma("omp simd reduction(min : dmin, umin) reduction(max : dmax, umax)")
#else
#define ENTRAIN_SIMD
#define ENTRAIN_SIMD_SUM_NB
#define ENTRAIN_SIMD_SPAN
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(ENTRAIN_NO_CLONES)
// Same IEEE operations in every clone (-ffp-contract=off): identical bits, only wider vectors.
#define ENTRAIN_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ENTRAIN_CLONES
#endif

// The fast transform over one block (n <= kBlock) in short passes over L1-resident arrays.
// Each pass is a small loop with 64-bit lanes only: the widest clone runs 8 elements per vector,
// keeps its state in registers, and the out-of-order core overlaps several iterations of a
// pass's long polynomial chains (one fused loop spilled, ran at half the width and stalled on
// those chains: 14 ns against 10). The operations per element are those of the variant's
// definition, in the same order, so every clone, pass split and compiler gives the same bits.
struct FastScratch {
  uint64_t w0[kBlock], w1[kBlock], w2[kBlock], w3[kBlock];  // one Philox block per element
  double r1[kBlock], r2[kBlock];                            // Box-Muller radii
  double z0[kBlock], z1[kBlock], z2[kBlock];                // normals, then V, alpha, beta
  double ca[kBlock], sa[kBlock], cb[kBlock], sb[kBlock];    // cos and sin of alpha, beta
};

// Finite and in range, as branch-free comparisons (NaN compares false) so the loops vectorise.
inline bool in_u_star(double x) { return x >= 0.0 && x <= std::numeric_limits<double>::max(); }
inline bool in_diameter(double x) { return x > 0.0 && x <= std::numeric_limits<double>::max(); }
inline bool finite3(double a, double b, double c) {
  const double m = std::numeric_limits<double>::max();
  return a >= -m && a <= m && b >= -m && b <= m && c >= -m && c <= m;
}

// Lane types of a pass body: one double (the loop the compiler vectorises) or a pack of K x 8.
struct Scalar {
  using T = double;
  using U = uint64_t;
  static ENTRAIN_INLINE T ld(const double* p) { return *p; }
  static ENTRAIN_INLINE U ldu(const uint64_t* p) { return *p; }
  static ENTRAIN_INLINE void st(double* p, const T& x) { *p = x; }
};
#ifdef ENTRAIN_FAST_PACKS
template <int K>
struct Packed {
  using T = fast::Pack<K>;
  using U = fast::PackU<K>;
  static ENTRAIN_INLINE T ld(const double* p) { return T::load(p); }
  static ENTRAIN_INLINE U ldu(const uint64_t* p) { return U::load(p); }
  static ENTRAIN_INLINE void st(double* p, const T& x) { x.store(p); }
};
#endif

// Runs body(lanes, j) over [0, n): packs of K x 8 first (K > 0, GCC), the rest one by one in a
// vectorised loop. Both forms are the same operations, so the split point changes no bits.
template <int K, class F>
ENTRAIN_INLINE void each(size_t n, F&& body) {
  size_t j0 = 0;
#ifdef ENTRAIN_FAST_PACKS
  if constexpr (K > 0)
    for (; j0 + 8 * K <= n; j0 += 8 * K) body(Packed<K>{}, j0);
#endif
ENTRAIN_SIMD
  for (size_t j = j0; j < n; ++j) body(Scalar{}, j);
}

// The version 1 draws of the fast transform: Box-Muller normals, then the lognormal speed
// and alpha and the normal beta, into t.z0..z2.
template <int K>
ENTRAIN_INLINE void lognormal_passes(const LaunchSetup& s, size_t n, const double* median,
                                     const double* sigma, FastScratch& t) {
  // Box-Muller: both normals of (w0, w1), one of (w2, w3).
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    D::st(t.r1 + j, -2.0 * fast::log_t(fast::uniform32_t(D::ldu(t.w0 + j))));
    D::st(t.r2 + j, -2.0 * fast::log_t(fast::uniform32_t(D::ldu(t.w2 + j))));
  });
ENTRAIN_SIMD
  for (size_t j = 0; j < n; ++j) {
    t.r1[j] = std::sqrt(t.r1[j]);
    t.r2[j] = std::sqrt(t.r2[j]);
  }
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    typename D::T s1, c1;
    fast::sincos_2pi_word_t(D::ldu(t.w1 + j), s1, c1);
    const typename D::T r1 = D::ld(t.r1 + j);
    D::st(t.z0 + j, r1 * c1);
    D::st(t.z1 + j, r1 * s1);
  });
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    typename D::T s2, c2;
    fast::sincos_2pi_word_t(D::ldu(t.w3 + j), s2, c2);
    D::st(t.z2 + j, D::ld(t.r2 + j) * c2);
  });
  // Speed, angles and the vector: V = median e^(sigma z0), alpha = median_a e^(sigma_a z1),
  // beta = mean_b + std_b z2 (alpha and beta clamped to [0, pi/2] and [-pi/2, pi/2]), then
  // compose()'s formula.
  const double am = s.p.alpha_median_rad, as = s.p.alpha_sigma_ln;
  const double bm = s.p.beta_mean_rad, bs = s.p.beta_std_rad;
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    using T = typename D::T;
    D::st(t.z0 + j, D::ld(median + j) * fast::exp_t(D::ld(sigma + j) * D::ld(t.z0 + j)));
    const T al = am * fast::exp_t(as * D::ld(t.z1 + j));
    D::st(t.z1 + j, fast::select(al < 0.0, T(0.0), fast::select(al > kHalfPi, T(kHalfPi), al)));
    const T be = bm + bs * D::ld(t.z2 + j);
    D::st(t.z2 + j, fast::select(be < -kHalfPi, T(-kHalfPi), fast::select(be > kHalfPi, T(kHalfPi), be)));
  });
}

// The vector from V, alpha and beta in t.z0..z2, with the checks of sample_launch folded in.
template <int K>
ENTRAIN_INLINE size_t geometry_passes(const LaunchSetup& s, size_t n, const uint64_t* ok,
                                      FastScratch& t, double* u, double* v, double* w) {
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    typename D::T sa, ca;
    fast::sincos_half_pi_t(D::ld(t.z1 + j), sa, ca);
    D::st(t.sa + j, sa);
    D::st(t.ca + j, ca);
  });
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    typename D::T sb, cb;
    fast::sincos_half_pi_t(D::ld(t.z2 + j), sb, cb);
    D::st(t.sb + j, sb);
    D::st(t.cb + j, cb);
  });
  // The vector, with the checks of sample_launch folded in (one pass fewer over the outputs):
  // an element whose input was bad (ok = 0) or whose result is not finite is NaN and counted.
  const bool check = s.check;
  size_t nb = 0;
ENTRAIN_SIMD_SUM_NB
  for (size_t j = 0; j < n; ++j) {
    const double ca = t.ca[j], sa = t.sa[j], cb = t.cb[j], sb = t.sb[j];
    const double inv = t.z0[j] / std::sqrt(cb * cb + ca * ca * (sb * sb));
    const double uu = ca * cb * inv, vv = ca * sb * inv, ww = sa * cb * inv;
    const bool bad = check && !(ok[j] && finite3(uu, vv, ww));
    u[j] = bad ? kNaN : uu;
    v[j] = bad ? kNaN : vv;
    w[j] = bad ? kNaN : ww;
    nb += bad ? 1 : 0;
  }
  return nb;
}

// The fast transform's draws under the version 2 shapes, the draw mapping of forms_draws, in
// passes like the lognormal ones: V, alpha and beta into t.z0..z2. t.sa and t.ca serve as
// scratch for the radii (the geometry passes overwrite them).
template <int K, bool SW, bool AW>
ENTRAIN_INLINE void forms_passes(const LaunchSetup& s, size_t n, const double* median,
                                 const double* sigma, FastScratch& t) {
  // -2 ln u1 and -2 ln u3 (and -2 ln u2, the beta radius when both shapes are Weibull).
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    D::st(t.r1 + j, -2.0 * fast::log_t(fast::uniform32_t(D::ldu(t.w0 + j))));
    D::st(t.r2 + j, -2.0 * fast::log_t(fast::uniform32_t(D::ldu(t.w2 + j))));
    if constexpr (SW && AW) D::st(t.sa + j, -2.0 * fast::log_t(fast::uniform32_t(D::ldu(t.w1 + j))));
  });
  // The radius of the normals used: pair A (Weibull alpha), pair B (Weibull speed), or u2's.
ENTRAIN_SIMD
  for (size_t j = 0; j < n; ++j) t.ca[j] = std::sqrt(SW && AW ? t.sa[j] : (SW ? t.r2[j] : t.r1[j]));
  const double am = s.p.alpha_median_rad, as = s.p.alpha_sigma_ln;
  const double aws = s.p.alpha_weibull_scale_rad, awk = s.p.alpha_weibull_k, swk = s.p.speed_weibull_k;
  const double bm = s.p.beta_mean_rad, bs = s.p.beta_std_rad;
  each<K>(n, [&](auto L, size_t j) ENTRAIN_LAMBDA_INLINE {
    using D = decltype(L);
    using T = typename D::T;
    T sn, cs;
    fast::sincos_2pi_word_t(D::ldu((SW ? t.w3 : t.w1) + j), sn, cs);
    const T r = D::ld(t.ca + j);
    T V, a, b;
    if constexpr (SW)
      V = D::ld(median + j) * fast::exp_t(fast::log_t(0.5 * D::ld(t.r1 + j) * kInvLn2) / swk);
    else
      V = D::ld(median + j) * fast::exp_t(D::ld(sigma + j) * (r * cs));
    if constexpr (AW)
      a = aws * fast::exp_t(fast::log_t(0.5 * D::ld(t.r2 + j)) / awk);
    else
      a = am * fast::exp_t(as * (r * sn));
    if constexpr (AW && !SW)
      b = bm + bs * (r * sn);
    else
      b = bm + bs * (r * cs);
    D::st(t.z0 + j, V);
    D::st(t.z1 + j, fast::select(a < 0.0, T(0.0), fast::select(a > kHalfPi, T(kHalfPi), a)));
    D::st(t.z2 + j, fast::select(b < -kHalfPi, T(-kHalfPi), fast::select(b > kHalfPi, T(kHalfPi), b)));
  });
}

// The fast transform of one block after its Philox words are in t.w0..w3.
template <int K>
ENTRAIN_INLINE size_t fast_passes(const LaunchSetup& s, size_t n, const double* median,
                                  const double* sigma, const uint64_t* ok, FastScratch& t,
                                  double* u, double* v, double* w) {
  if (s.speed_weibull && s.alpha_weibull)
    forms_passes<K, true, true>(s, n, median, sigma, t);
  else if (s.speed_weibull)
    forms_passes<K, true, false>(s, n, median, sigma, t);
  else if (s.alpha_weibull)
    forms_passes<K, false, true>(s, n, median, sigma, t);
  else
    lognormal_passes<K>(s, n, median, sigma, t);
  return geometry_passes<K>(s, n, ok, t, u, v, w);
}

// One block of the fast transform: Philox words, then the passes. One form per instruction
// set, chosen once per process (fast_kernel_for_cpu); all give the same bits.
using FastKernel = size_t (*)(const LaunchSetup& s, size_t n, const uint64_t* id,
                              const double* median, const double* sigma, const uint64_t* ok,
                              FastScratch& t, double* u, double* v, double* w);

size_t fast_kernel_generic(const LaunchSetup& s, size_t n, const uint64_t* id,
                           const double* median, const double* sigma, const uint64_t* ok,
                           FastScratch& t, double* u, double* v, double* w) {
  philox_block_generic(s.seed, s.purpose, s.step, 0, n, id, t.w0, t.w1, t.w2, t.w3);
  return fast_passes<0>(s, n, median, sigma, ok, t, u, v, w);
}
#ifdef ENTRAIN_PHILOX_X86
// Packs of 4 x 8 on AVX-512 (32 registers); on AVX2 a V8d is already two registers.
__attribute__((target("avx512f"))) size_t fast_kernel_avx512(
    const LaunchSetup& s, size_t n, const uint64_t* id, const double* median, const double* sigma,
    const uint64_t* ok, FastScratch& t, double* u, double* v, double* w) {
  philox_block_avx512(s.seed, s.purpose, s.step, 0, n, id, t.w0, t.w1, t.w2, t.w3);
  return fast_passes<4>(s, n, median, sigma, ok, t, u, v, w);
}
__attribute__((target("avx2"))) size_t fast_kernel_avx2(
    const LaunchSetup& s, size_t n, const uint64_t* id, const double* median, const double* sigma,
    const uint64_t* ok, FastScratch& t, double* u, double* v, double* w) {
  philox_block_avx2(s.seed, s.purpose, s.step, 0, n, id, t.w0, t.w1, t.w2, t.w3);
  return fast_passes<1>(s, n, median, sigma, ok, t, u, v, w);
}
#endif

FastKernel fast_kernel_for_cpu() {
#ifdef ENTRAIN_PHILOX_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return fast_kernel_avx512;
  if (__builtin_cpu_supports("avx2")) return fast_kernel_avx2;
#endif
  return fast_kernel_generic;
}

// One input column of a 1-D block: broadcast, contiguous or strided, each a plain loop.
ENTRAIN_INLINE void gather(const double* src, ptrdiff_t stride, size_t n, double* dst) {
  if (stride == 0) {
    const double x = src[0];
    for (size_t j = 0; j < n; ++j) dst[j] = x;
  } else if (stride == 1) {
    for (size_t j = 0; j < n; ++j) dst[j] = src[j];
  } else {
    for (size_t j = 0; j < n; ++j) dst[j] = src[ptrdiff_t(j) * stride];
  }
}

// Walks a batch in storage-independent order i = i0 + n0 * i1.
struct Cursor {
  size_t n0, i0 = 0, i1 = 0;
  explicit Cursor(size_t n0_) : n0(n0_) {}
  void next() {
    if (++i0 == n0) {
      i0 = 0;
      ++i1;
    }
  }
};

inline double at(const entrain_view& v, const Cursor& c) {
  return v.data[ptrdiff_t(c.i0) * v.stride0 + ptrdiff_t(c.i1) * v.stride1];
}
inline double& at(const entrain_out& v, const Cursor& c) {
  return v.data[ptrdiff_t(c.i0) * v.stride0 + ptrdiff_t(c.i1) * v.stride1];
}
inline uint64_t id_of(const Walk& w, const Cursor& c) {
  return w.id_base + uint64_t(c.i0) * uint64_t(w.id_s0) + uint64_t(c.i1) * uint64_t(w.id_s1);
}

inline bool good_u_star(double x) { return std::isfinite(x) && x >= 0.0; }
inline bool good_diameter(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace


// The blocks of sample_launch, each one pass over a block of at most kBlock elements. They are
// always inlined, so that every clone of sample_launch vectorises them with its own width.

// One block's ids, u* and d: a 1-D batch by strided gathers, a 2-D one through the cursor.
ENTRAIN_INLINE void load_block(const Walk& wk, bool flat, size_t start, size_t n, entrain_view u_star,
                               entrain_view d, Cursor& in, uint64_t* ids, double* us, double* dd) {
  if (flat) {
    const uint64_t ib = wk.id_base + uint64_t(start) * uint64_t(wk.id_s0), is = uint64_t(wk.id_s0);
    for (size_t j = 0; j < n; ++j) ids[j] = ib + uint64_t(j) * is;
    gather(u_star.data + ptrdiff_t(start) * u_star.stride0, u_star.stride0, n, us);
    gather(d.data + ptrdiff_t(start) * d.stride0, d.stride0, n, dd);
  } else {
    for (size_t j = 0; j < n; ++j, in.next()) {
      ids[j] = id_of(wk, in);
      us[j] = at(u_star, in);
      dd[j] = at(d, in);
    }
  }
}

// Classic vertical launch at sqrt(2 g d): deterministic, no draws.
ENTRAIN_INLINE void anderson_haff_block(const LaunchSetup& s, size_t n, const double* us, const double* dd,
                                        uint64_t* ok, double* bu, double* bv, double* bw) {
  for (size_t j = 0; j < n; ++j) {
    ok[j] = !s.check || (in_u_star(us[j]) && in_diameter(dd[j]));
    bu[j] = 0.0;
    bv[j] = 0.0;
    bw[j] = std::sqrt(2.0 * s.gravity_m_s2 * dd[j]);
  }
}

// The speed's median and spread per element, and whether its inputs are good. A bad element's
// parameters are replaced by harmless numbers (its result is NaN after the check).
ENTRAIN_INLINE void speed_block(const LaunchSetup& s, bool simple, size_t n, const double* us,
                                const double* dd, uint64_t* ok, double* med, double* sig) {
  if (simple) {  // the common case, vectorised: median = a + b u*, constant sigma_ln
    const double a = s.p.speed_median_a_m_s, b = s.p.speed_median_b, sg = s.p.speed_sigma_ln;
ENTRAIN_SIMD
    for (size_t j = 0; j < n; ++j) {
      const bool in_ok = in_u_star(us[j]) && in_diameter(dd[j]);
      const double m = a + b * (in_ok ? us[j] : 0.0);
      const bool good = in_ok && m > 0.0 && m <= std::numeric_limits<double>::max();
      ok[j] = !s.check || good;
      // Keep the kernel on harmless numbers; a bad element is NaN below.
      med[j] = s.check && !good ? 1.0 : m;
      sig[j] = sg;
    }
    return;
  }
  for (size_t j = 0; j < n; ++j) {
    const bool in_ok = in_u_star(us[j]) && in_diameter(dd[j]);
    speed_params(s, in_ok ? us[j] : 0.0, med[j], sig[j]);
    const bool good = in_ok && med[j] > 0.0 && std::isfinite(med[j]) && std::isfinite(sig[j]);
    ok[j] = !s.check || good;
    if (s.check && !good) {
      med[j] = 1.0;
      sig[j] = 0.0;
    }
  }
}

// Places a block's events in the domain (a policy other than extrapolate, the scheme's launch
// law): a clamped event moves into it, a refused one gets u* = NaN, which the element checks turn
// into NaN and count (refuse runs with the checks on). Bad elements are left to the checks.
ENTRAIN_INLINE void domain_block(const LaunchSetup& s, size_t n, double* us, double* dd, DomainTally& tally) {
  const Domain& dom = *s.domain;
  if (dom.known && dom.u_star_m_s.stated && n > 0) {
    // The common case first: the block's span of d and u* inside the domain, in one vector pass
    // (a NaN, which is a bad element, is either passed over or sends the block to the loop below,
    // which is exact either way).
    double dmin = dd[0], dmax = dd[0], umin = us[0], umax = us[0];
ENTRAIN_SIMD_SPAN
    for (size_t j = 0; j < n; ++j) {
      dmin = dd[j] < dmin ? dd[j] : dmin;
      dmax = dd[j] > dmax ? dd[j] : dmax;
      umin = us[j] < umin ? us[j] : umin;
      umax = us[j] > umax ? us[j] : umax;
    }
    if (dom.diameter_m.contains(dmin) && dom.diameter_m.contains(dmax) && dom.u_star_m_s.contains(umin) &&
        dom.u_star_m_s.contains(umax))
      return;
  }
  for (size_t j = 0; j < n; ++j) {
    if (!(good_u_star(us[j]) && good_diameter(dd[j]))) continue;
    const Placement pl = place_launch(*s.domain, s.domain_policy, dd[j], us[j]);
    tally.add(pl);
    if (pl.refused) us[j] = kNaN;
  }
}

// The fast kernel on one block; it checks and counts its own outputs. Small blocks are padded to
// a multiple of 16 (the widest clone handles 8 or 16 per iteration) so that they run the vector
// loops, not the scalar remainders; the padding's results are discarded. Below 4 the scalar loop
// is cheaper.
ENTRAIN_INLINE size_t fast_block(const LaunchSetup& s, const FastKernel& kernel, bool direct, size_t n,
                                 uint64_t* ids, double* med, double* sig, uint64_t* ok, FastScratch& t,
                                 double* bu, double* bv, double* bw) {
  size_t np = n;
  if (!direct && n >= 4) {
    np = (n + 15) & ~size_t(15);
    for (size_t j = n; j < np; ++j) {
      ids[j] = 0;
      med[j] = 1.0;
      sig[j] = 0.0;
      ok[j] = 1;  // finite results: never counted
    }
  }
  return kernel(s, np, ids, med, sig, ok, t, bu, bv, bw);
}

// NaN for every element whose input was bad or whose result is not finite; their count.
ENTRAIN_INLINE size_t check_block(size_t n, const uint64_t* ok, double* bu, double* bv, double* bw) {
  size_t nb = 0;
ENTRAIN_SIMD_SUM_NB
  for (size_t j = 0; j < n; ++j) {
    const bool b_ = !(ok[j] && finite3(bu[j], bv[j], bw[j]));
    bu[j] = b_ ? kNaN : bu[j];
    bv[j] = b_ ? kNaN : bv[j];
    bw[j] = b_ ? kNaN : bw[j];
    nb += b_ ? 1 : 0;
  }
  return nb;
}

// A block computed in the scratch columns, written to the outputs.
ENTRAIN_INLINE void store_block(bool contiguous, size_t start, size_t n, const double* ou, const double* ov,
                                const double* ow, Cursor& out, entrain_out u, entrain_out v, entrain_out w) {
  if (contiguous) {
    const ptrdiff_t o = ptrdiff_t(start);
    for (size_t j = 0; j < n; ++j) {
      u.data[o + ptrdiff_t(j)] = ou[j];
      v.data[o + ptrdiff_t(j)] = ov[j];
      w.data[o + ptrdiff_t(j)] = ow[j];
    }
  } else {
    for (size_t j = 0; j < n; ++j, out.next()) {
      at(u, out) = ou[j];
      at(v, out) = ov[j];
      at(w, out) = ow[j];
    }
  }
}

// Cloned: the gather, check and scatter loops vectorise with the kernel's width, and the fast
// passes are inlined into each clone.
ENTRAIN_CLONES
size_t sample_launch(const LaunchSetup& s, const Walk& wk, entrain_view u_star, entrain_view d,
                     entrain_out u, entrain_out v, entrain_out w, DomainTally& domain) {
  const size_t total = wk.n0 * wk.n1;
  const bool placed = s.domain_policy != ENTRAIN_DOMAIN_EXTRAPOLATE && s.model == ENTRAIN_LAUNCH_SCHEME;
  const bool simple = s.model == ENTRAIN_LAUNCH_SCHEME && s.p.speed_rule == 0;
  const bool flat = wk.n1 == 1;  // 1-D batch: element index = start + j, no cursor
  const bool contiguous = flat && u.stride0 == 1 && v.stride0 == 1 && w.stride0 == 1;
  size_t bad = 0;
  uint64_t ids[kBlock], ok[kBlock];
  double us[kBlock], dd[kBlock], med[kBlock], sig[kBlock], ou[kBlock], ov[kBlock], ow[kBlock];
  FastScratch t;
  static const FastKernel fast_kernel = fast_kernel_for_cpu();
  Cursor in(wk.n0), out(wk.n0);
  for (size_t start = 0; start < total; start += kBlock) {
    const size_t n = total - start < kBlock ? total - start : kBlock;
    load_block(wk, flat, start, n, u_star, d, in, ids, us, dd);
    if (placed) domain_block(s, n, us, dd, domain);
    // Large contiguous blocks are written in place; the rest go through ou/ov/ow.
    const bool direct = contiguous && n >= 64;
    double* const bu = direct ? u.data + start : ou;
    double* const bv = direct ? v.data + start : ov;
    double* const bw = direct ? w.data + start : ow;
    bool self_checked = false;  // the fast kernel checks (and counts) its own outputs
    if (s.model == ENTRAIN_LAUNCH_ANDERSON_HAFF) {
      anderson_haff_block(s, n, us, dd, ok, bu, bv, bw);
    } else {
      speed_block(s, simple, n, us, dd, ok, med, sig);
      if (s.transform == ENTRAIN_TRANSFORM_FAST) {
        bad += fast_block(s, fast_kernel, direct, n, ids, med, sig, ok, t, bu, bv, bw);
        self_checked = true;
      } else {
        launch_exact(s, n, ids, med, sig, bu, bv, bw);
      }
    }
    if (s.check && !self_checked) bad += check_block(n, ok, bu, bv, bw);
    if (!direct) store_block(contiguous, start, n, ou, ov, ow, out, u, v, w);
  }
  return bad;
}

double poisson_from_uniforms(double lambda, double u1, double u2) {
  if (lambda <= 0.0) return 0.0;
  if (lambda < 64.0) {
    // Inversion by sequential search: one uniform, exact to rounding; at most ~lambda + 12
    // sqrt(lambda) + 30 terms before the pmf underflows relative to the sum.
    double p = std::exp(-lambda);
    double F = p;
    double k = 0.0;
    while (u1 > F) {
      k += 1.0;
      p *= lambda / k;
      const double next = F + p;
      if (next == F) break;  // the remaining tail is below rounding
      F = next;
    }
    return k;
  }
  // Large mean: Cornish-Fisher quantile of the Poisson from one Box-Muller normal (error of the
  // distribution O(lambda^-1), below 1e-3 in the CDF at lambda = 64).
  const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  const double sl = std::sqrt(lambda);
  const double q = lambda + sl * z + (z * z - 1.0) / 6.0 + (z * z * z - 7.0 * z) / (72.0 * sl);
  const double k = std::floor(q + 0.5);
  return k < 0.0 ? 0.0 : k;
}

// The threshold from Eq. 12 (or the material's form) at the material's default cohesion, placed
// in the domain under the call's policy when Placed.
template <bool Placed>
inline double own_threshold(const CountSetup& s, double d, Placement& pl) {
  double gamma = cohesion_gamma_N_m(s.p, d, s.c.gravity_m_s2, ENTRAIN_COHESION_SCHEME_DEFAULT, 0.0);
  if constexpr (Placed)
    if (good_diameter(d))
      pl = place_threshold(s.p, *s.domain, s.c.gravity_m_s2, s.domain_policy, ENTRAIN_COHESION_SCHEME_DEFAULT, 0.0,
                           d, gamma);
  return threshold_u_star(s.p, s.threshold_table, s.c, d, gamma);
}

// The count loop; Placed: each cell placed in the domain under a policy other than extrapolate,
// which compiles to the loop without it (and its speed) otherwise.
template <bool Placed>
size_t counts_loop(const CountSetup& s, const Walk& wk, entrain_view u_star, entrain_view d, entrain_view u_star_t,
                   entrain_view area, entrain_out counts, entrain_out expected, DomainTally& domain) {
  const size_t total = wk.n0 * wk.n1;
  size_t bad = 0;
  Cursor c(wk.n0);
  double last_d = kNaN, last_ut = kNaN;  // Eq. 12 once per distinct diameter in a row
  Placement last_pl;                     // and its placement in the domain
  ThresholdBand band;                    // the domain's thresholds at the last diameter placed
  for (size_t i = 0; i < total; ++i, c.next()) {
    double us = at(u_star, c);
    double dd = at(d, c);
    const double A = at(area, c);
    double ut;
    Placement pl;
    if (s.own_threshold) {
      if (!(dd == last_d)) {
        last_pl = Placement{};
        last_ut = own_threshold<Placed>(s, dd, last_pl);
        last_d = dd;
      }
      ut = last_ut;
      if constexpr (Placed) pl = last_pl;
    } else {
      ut = at(u_star_t, c);
    }
    bool refused = false;
    if constexpr (Placed) {
      if (good_u_star(us) && good_diameter(dd) && std::isfinite(ut) && ut >= 0.0) {
        if (!pl.refused) {
          const Placement pr = place_rate(s.p, s.threshold_table, *s.domain, s.c, s.domain_policy, s.own_threshold, band, dd, us, ut);
          if (!pl.outside()) pl = pr;
          pl.refused = pl.refused || pr.refused;
        }
        domain.add(pl);
        refused = pl.refused;
      }
    }
    const double lambda = rate_per_m2_s(s.p, s.rate_table, us, ut, dd) * A * s.dt_s * s.inv_weight;
    bool ok = !refused;
    if (s.check)
      ok = ok && good_u_star(us) && good_diameter(dd) && std::isfinite(A) && A >= 0.0 && std::isfinite(ut) &&
           ut >= 0.0 && std::isfinite(lambda);
    double k = kNaN, m = kNaN;
    if (ok) {
      m = lambda;
      if (lambda > 0.0) {  // a zero mean gives zero whatever the draw: skip the block
        const philox4x32_ctr_t r = philox(s.seed, s.purpose, id_of(wk, c), s.step, 0);
        k = poisson_from_uniforms(lambda, u53(r.v[0], r.v[1]), u53(r.v[2], r.v[3]));
      } else {
        k = std::isnan(lambda) ? kNaN : 0.0;  // NaN only with checks off
      }
    } else {
      ++bad;
    }
    at(counts, c) = k;
    if (expected.data) at(expected, c) = m;
  }
  return bad;
}

size_t sample_counts(const CountSetup& s, const Walk& wk, entrain_view u_star, entrain_view d,
                     entrain_view u_star_t, entrain_view area, entrain_out counts,
                     entrain_out expected, DomainTally& domain) {
  if (s.domain_policy == ENTRAIN_DOMAIN_EXTRAPOLATE)
    return counts_loop<false>(s, wk, u_star, d, u_star_t, area, counts, expected, domain);
  return counts_loop<true>(s, wk, u_star, d, u_star_t, area, counts, expected, domain);
}

}  // namespace entrain::detail
