// Body of the vectorised pair pass (pair_pass.hpp), included by pair_pass_{baseline,avx2,avx512}.cpp
// inside an anonymous namespace, so that each ISA's copy has internal linkage (no AVX-512 code
// can be picked by the linker for a baseline caller). It uses no library templates for the same
// reason: only builtins, intrinsics (always inlined) and plain loops.
//
// A block is done in two steps:
//   1. gather: the two grains' position, radius, velocity and spin of every pair are copied into
//      the block's structure-of-arrays rows G. With AVX2 and AVX-512 this is a 4x4 or 4x8
//      transpose of the packed grain lines (one load per 4 values and two shuffles per 4x4),
//      where the compiler would emit a load and an insert per value and lane for A[4 * i + c];
//   2. the per-pair pass over those rows (contiguous vector loads only).
// The per-pair arithmetic is the contact law of dem/contact/, the functions the scalar pass
// (force_pass.cpp) calls: written as conditional expressions, they become selects here. A select
// between a value and 1.0 (a skipped rescale) or between a value and the unchanged input is
// exact, so the results are bit-identical to the scalar pass. Divisions and square roots are
// given safe operands in the lanes whose result is discarded, so no lane computes NaN or traps.

// Rows of G (stride gs): 0-3 x y z r of j, 4-7 of i, 8-13 v and omega of i, 14-19 of j.
// With AVX-512, rows 20-25 hold hx hy hz fn kn sq of the pairs in contact, in their order.
enum : int { kGxj = 0, kGxi = 4, kGvi = 8, kGvj = 14, kGrows = 20, kGhist = 20 };
static_assert(kGhist + 6 == entrain::dem::detail::kPassRows, "scratch rows");

template <bool ROT>
inline void gather_scalar(const entrain::dem::detail::PairPassArgs& a, std::size_t k0) {
  const double* __restrict A = a.A;
  const double* __restrict B = a.B;
  double* __restrict G = a.G;
  const std::size_t S = a.gs;
  for (std::size_t k = k0; k < a.n; ++k) {
    const std::ptrdiff_t i = a.I[k], j = a.J[k];
    for (int c = 0; c < 4; ++c) {
      G[(kGxj + c) * S + k] = A[4 * j + c];
      G[(kGxi + c) * S + k] = A[4 * i + c];
    }
    for (int c = 0; c < (ROT ? 6 : 3); ++c) {
      G[(kGvi + c) * S + k] = B[8 * i + c];
      G[(kGvj + c) * S + k] = B[8 * j + c];
    }
  }
}

#if defined(__AVX512F__)
// Lines of 4 doubles at base + STRIDE * idx[l] + OFF, l = 0..7, transposed into 4 registers of 8.
template <int STRIDE, int OFF>
inline void transpose_lines_to(const double* __restrict base, const std::int32_t* __restrict idx,
                               __m512d* o) {
#define ENTRAIN_LINE(l) _mm256_loadu_pd(base + STRIDE * static_cast<std::ptrdiff_t>(idx[l]) + OFF)
  const __m512d p = _mm512_insertf64x4(_mm512_castpd256_pd512(ENTRAIN_LINE(0)), ENTRAIN_LINE(2), 1);
  const __m512d q = _mm512_insertf64x4(_mm512_castpd256_pd512(ENTRAIN_LINE(1)), ENTRAIN_LINE(3), 1);
  const __m512d p2 = _mm512_insertf64x4(_mm512_castpd256_pd512(ENTRAIN_LINE(4)), ENTRAIN_LINE(6), 1);
  const __m512d q2 = _mm512_insertf64x4(_mm512_castpd256_pd512(ENTRAIN_LINE(5)), ENTRAIN_LINE(7), 1);
#undef ENTRAIN_LINE
  const __m512d t0 = _mm512_unpacklo_pd(p, q), t1 = _mm512_unpackhi_pd(p, q);
  const __m512d t2 = _mm512_unpacklo_pd(p2, q2), t3 = _mm512_unpackhi_pd(p2, q2);
  o[0] = _mm512_shuffle_f64x2(t0, t2, _MM_SHUFFLE(2, 0, 2, 0));
  o[1] = _mm512_shuffle_f64x2(t1, t3, _MM_SHUFFLE(2, 0, 2, 0));
  o[2] = _mm512_shuffle_f64x2(t0, t2, _MM_SHUFFLE(3, 1, 3, 1));
  o[3] = _mm512_shuffle_f64x2(t1, t3, _MM_SHUFFLE(3, 1, 3, 1));
}
// The same, stored as the first NOUT rows (the unused shuffles are dead code).
template <int STRIDE, int OFF, int NOUT>
inline void transpose_lines(const double* __restrict base, const std::int32_t* __restrict idx,
                            double* o0, double* o1, double* o2, double* o3) {
  __m512d o[4];
  transpose_lines_to<STRIDE, OFF>(base, idx, o);
  _mm512_storeu_pd(o0, o[0]);
  _mm512_storeu_pd(o1, o[1]);
  if (NOUT > 2) _mm512_storeu_pd(o2, o[2]);
  if (NOUT > 3) _mm512_storeu_pd(o3, o[3]);
}
constexpr std::size_t kLines = 8;
#elif defined(__AVX2__)
// Lines of 4 doubles at base + STRIDE * idx[l] + OFF, l = 0..3, transposed into NOUT rows of 4.
template <int STRIDE, int OFF, int NOUT>
inline void transpose_lines(const double* __restrict base, const std::int32_t* __restrict idx,
                            double* o0, double* o1, double* o2, double* o3) {
#define ENTRAIN_LINE(l) _mm256_loadu_pd(base + STRIDE * static_cast<std::ptrdiff_t>(idx[l]) + OFF)
  const __m256d r0 = ENTRAIN_LINE(0), r1 = ENTRAIN_LINE(1), r2 = ENTRAIN_LINE(2), r3 = ENTRAIN_LINE(3);
#undef ENTRAIN_LINE
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  _mm256_storeu_pd(o0, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(o1, _mm256_permute2f128_pd(t1, t3, 0x20));
  if (NOUT > 2) _mm256_storeu_pd(o2, _mm256_permute2f128_pd(t0, t2, 0x31));
  if (NOUT > 3) _mm256_storeu_pd(o3, _mm256_permute2f128_pd(t1, t3, 0x31));
}
constexpr std::size_t kLines = 4;
#endif

#if defined(__AVX512F__) || defined(__AVX2__)
/// Velocity and spin rows of the kLines pairs whose indices start at I and J, into g (stride S).
template <bool ROT>
inline void gather_velocities(const double* B, const std::int32_t* I, const std::int32_t* J,
                              double* g, std::size_t S) {
  transpose_lines<8, 0, ROT ? 4 : 3>(B, I, g + kGvi * S, g + (kGvi + 1) * S, g + (kGvi + 2) * S,
                                     g + (kGvi + 3) * S);
  transpose_lines<8, 0, ROT ? 4 : 3>(B, J, g + kGvj * S, g + (kGvj + 1) * S, g + (kGvj + 2) * S,
                                     g + (kGvj + 3) * S);
  if (ROT) {
    transpose_lines<8, 4, 2>(B, I, g + (kGvi + 4) * S, g + (kGvi + 5) * S, nullptr, nullptr);
    transpose_lines<8, 4, 2>(B, J, g + (kGvj + 4) * S, g + (kGvj + 5) * S, nullptr, nullptr);
  }
}
#endif

template <bool ROT>
void gather(const entrain::dem::detail::PairPassArgs& a) {
  std::size_t k = 0;
#if defined(__AVX512F__) || defined(__AVX2__)
  const std::size_t S = a.gs;
  for (; k + kLines <= a.n; k += kLines) {
    double* g = a.G + k;
    const std::int32_t* I = a.I + k;
    const std::int32_t* J = a.J + k;
    transpose_lines<4, 0, 4>(a.A, J, g + kGxj * S, g + (kGxj + 1) * S, g + (kGxj + 2) * S,
                             g + (kGxj + 3) * S);
    transpose_lines<4, 0, 4>(a.A, I, g + kGxi * S, g + (kGxi + 1) * S, g + (kGxi + 2) * S,
                             g + (kGxi + 3) * S);
    gather_velocities<ROT>(a.B, I, J, g, S);
  }
#endif
  gather_scalar<ROT>(a, k);
}

/// The per-pair pass over the gathered rows: the contact law (dem/contact/) in every lane.
/// Forced inline into pass_body: GCC's size estimate counts the law's inlined calls and would
/// otherwise keep it out of line.
template <bool ROT, bool FRIC>
[[gnu::always_inline]] inline void pass_rows(const entrain::dem::detail::PairPassArgs& a) {
  namespace ct = entrain::dem::contact;
  const double* __restrict G = a.G;
  const std::size_t S = a.gs;
  const std::ptrdiff_t Sd = static_cast<std::ptrdiff_t>(S);
  double* __restrict HX = a.HX;
  double* __restrict HY = a.HY;
  double* __restrict HZ = a.HZ;
  double* __restrict FN = a.FN;
  const double* __restrict KN = a.KN;
  const double* __restrict SQ = a.SQ;
  double* __restrict Ox = a.fx;
  double* __restrict Oy = a.fy;
  double* __restrict Oz = a.fz;
  double* __restrict Tix = a.tix;
  double* __restrict Tiy = a.tiy;
  double* __restrict Tiz = a.tiz;
  double* __restrict Tjx = a.tjx;
  double* __restrict Tjy = a.tjy;
  double* __restrict Tjz = a.tjz;
  const double Lx = a.Lx, Ly = a.Ly, hLx = a.hLx, hLy = a.hLy;
  const ct::LawConstants law = a.law;
  const double h = a.dt;
  const std::size_t n = a.n;
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = ct::minimum_image(G[kGxj * S + k] - G[kGxi * S + k], Lx, hLx);
    const double dy = ct::minimum_image(G[(kGxj + 1) * S + k] - G[(kGxi + 1) * S + k], Ly, hLy);
    const double dz = G[(kGxj + 2) * S + k] - G[(kGxi + 2) * S + k];
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double Ri = G[(kGxi + 3) * S + k], Rj = G[(kGxj + 3) * S + k];
    const bool touch = ct::touching(r2, Ri, Rj);
    const ct::PairContact c = ct::pair_contact(dx, dy, dz, r2, Ri, Rj);
    double vrx, vry, vrz;
    ct::pair_contact_velocity<ROT>(G + kGvi * S + k, G + kGvj * S + k, Sd, c, vrx, vry, vrz);
    const double vn = ct::normal_velocity(vrx, vry, vrz, c.nx, c.ny, c.nz);
    const ct::Coefficients co = ct::coefficients(law, KN[k], SQ[k]);
    const double Fn = ct::normal_force(co.kn, co.cn, c.delta, vn);
    double ftx = 0.0, fty = 0.0, ftz = 0.0;
    double hx = HX[k], hy = HY[k], hz = HZ[k];
    if (FRIC) {
      double vtx, vty, vtz;
      ct::advance_spring<true>(hx, hy, hz, vrx, vry, vrz, vn, c.nx, c.ny, c.nz, h, vtx, vty, vtz);
      ct::tangential_force(co.ks, co.cs, ct::coulomb_limit(law.mu, Fn), hx, hy, hz, vtx, vty,
                           vtz, ftx, fty, ftz);
    }
    // Pairs apart forget their history (as the scalar pass: zeroed only when some of it is
    // non-zero, which keeps the sign of a zero) and exert nothing (+0 added to a sum is exact).
    const double fn_in = FN[k], hx_in = HX[k], hy_in = HY[k], hz_in = HZ[k];
    const bool keep = fn_in == 0.0 && hx_in == 0.0 && hy_in == 0.0 && hz_in == 0.0;
    HX[k] = touch ? hx : (keep ? hx_in : 0.0);
    HY[k] = touch ? hy : (keep ? hy_in : 0.0);
    HZ[k] = touch ? hz : (keep ? hz_in : 0.0);
    FN[k] = touch ? Fn : (keep ? fn_in : 0.0);
    double Fx, Fy, Fz;
    ct::force_on_i(Fn, c.nx, c.ny, c.nz, ftx, fty, ftz, Fx, Fy, Fz);
    Ox[k] = touch ? Fx : 0.0;
    Oy[k] = touch ? Fy : 0.0;
    Oz[k] = touch ? Fz : 0.0;
    if (ROT && FRIC) {
      double cx, cy, cz;
      ct::torque_direction(c.nx, c.ny, c.nz, ftx, fty, ftz, cx, cy, cz);
      Tix[k] = touch ? c.ai * cx : 0.0;
      Tiy[k] = touch ? c.ai * cy : 0.0;
      Tiz[k] = touch ? c.ai * cz : 0.0;
      Tjx[k] = touch ? c.aj * cx : 0.0;
      Tjy[k] = touch ? c.aj * cy : 0.0;
      Tjz[k] = touch ? c.aj * cz : 0.0;
    }
  }
}

// The scatter, in list order: grain i's force and torque summed over its run and added to its
// line when the run ends; grain j's line gets -F and its torque at once. The vector versions
// add whole lines (6 values and 2 zeros) built by transposing the block's result rows; each
// element sees the same additions in the same order as scatter_scalar (a - b is a + (-b)).
template <bool TQ>
inline void scatter_scalar(const entrain::dem::detail::PairPassArgs& a, std::size_t k0) {
  entrain::dem::detail::PairPassArgs::Run& r = *a.run;
  double* __restrict F = a.F;
  for (std::size_t k = k0; k < a.n; ++k) {
    const std::int32_t i = a.I[k], j = a.J[k];
    if (i != r.cur) {
      entrain::dem::detail::flush_run(r, F);
      r.cur = i;
    }
    double* __restrict fj = F + 8 * static_cast<std::ptrdiff_t>(j);
    r.sum[0] += a.fx[k];
    r.sum[1] += a.fy[k];
    r.sum[2] += a.fz[k];
    fj[0] -= a.fx[k];
    fj[1] -= a.fy[k];
    fj[2] -= a.fz[k];
    if (TQ) {
      r.sum[3] += a.tix[k];
      r.sum[4] += a.tiy[k];
      r.sum[5] += a.tiz[k];
      fj[3] += a.tjx[k];
      fj[4] += a.tjy[k];
      fj[5] += a.tjz[k];
    }
  }
}

#if defined(__AVX512F__)
// Rows r0..r5 of 8 lanes into 8 lines [r0 r1 r2 r3 r4 r5 0 0] of lane l (an 8x8 transpose).
inline void lines8(const double* r0, const double* r1, const double* r2, const double* r3,
                   const double* r4, const double* r5, bool neg3, __m512d* out) {
  __m512d a0 = _mm512_loadu_pd(r0), a1 = _mm512_loadu_pd(r1), a2 = _mm512_loadu_pd(r2);
  if (neg3) {  // -F for grain j: -0 - x is -x exactly, signed zeros included
    const __m512d m0 = _mm512_set1_pd(-0.0);
    a0 = _mm512_sub_pd(m0, a0);
    a1 = _mm512_sub_pd(m0, a1);
    a2 = _mm512_sub_pd(m0, a2);
  }
  const __m512d a3 = r3 ? _mm512_loadu_pd(r3) : _mm512_setzero_pd();
  const __m512d a4 = r4 ? _mm512_loadu_pd(r4) : _mm512_setzero_pd();
  const __m512d a5 = r5 ? _mm512_loadu_pd(r5) : _mm512_setzero_pd();
  const __m512d z = _mm512_setzero_pd();
  const __m512d t0 = _mm512_unpacklo_pd(a0, a1), t1 = _mm512_unpackhi_pd(a0, a1);
  const __m512d t2 = _mm512_unpacklo_pd(a2, a3), t3 = _mm512_unpackhi_pd(a2, a3);
  const __m512d t4 = _mm512_unpacklo_pd(a4, a5), t5 = _mm512_unpackhi_pd(a4, a5);
  const __m512d u0 = _mm512_shuffle_f64x2(t0, t2, 0x88), u1 = _mm512_shuffle_f64x2(t0, t2, 0xdd);
  const __m512d u2 = _mm512_shuffle_f64x2(t1, t3, 0x88), u3 = _mm512_shuffle_f64x2(t1, t3, 0xdd);
  const __m512d u4 = _mm512_shuffle_f64x2(t4, z, 0x88), u5 = _mm512_shuffle_f64x2(t4, z, 0xdd);
  const __m512d u6 = _mm512_shuffle_f64x2(t5, z, 0x88), u7 = _mm512_shuffle_f64x2(t5, z, 0xdd);
  out[0] = _mm512_shuffle_f64x2(u0, u4, 0x88);
  out[4] = _mm512_shuffle_f64x2(u0, u4, 0xdd);
  out[2] = _mm512_shuffle_f64x2(u1, u5, 0x88);
  out[6] = _mm512_shuffle_f64x2(u1, u5, 0xdd);
  out[1] = _mm512_shuffle_f64x2(u2, u6, 0x88);
  out[5] = _mm512_shuffle_f64x2(u2, u6, 0xdd);
  out[3] = _mm512_shuffle_f64x2(u3, u7, 0x88);
  out[7] = _mm512_shuffle_f64x2(u3, u7, 0xdd);
}
#elif defined(__AVX2__)
// Rows r0..r5 of 4 lanes into 4 lines [r0 r1 r2 r3 | r4 r5 0 0] (two halves per lane, out[2 l]
// and out[2 l + 1]).
inline void lines4(const double* r0, const double* r1, const double* r2, const double* r3,
                   const double* r4, const double* r5, bool neg3, __m256d* out) {
  __m256d a0 = _mm256_loadu_pd(r0), a1 = _mm256_loadu_pd(r1), a2 = _mm256_loadu_pd(r2);
  if (neg3) {  // -F for grain j: -0 - x is -x exactly, signed zeros included
    const __m256d m0 = _mm256_set1_pd(-0.0);
    a0 = _mm256_sub_pd(m0, a0);
    a1 = _mm256_sub_pd(m0, a1);
    a2 = _mm256_sub_pd(m0, a2);
  }
  const __m256d z = _mm256_setzero_pd();
  const __m256d a3 = r3 ? _mm256_loadu_pd(r3) : z;
  const __m256d a4 = r4 ? _mm256_loadu_pd(r4) : z;
  const __m256d a5 = r5 ? _mm256_loadu_pd(r5) : z;
  const __m256d t0 = _mm256_unpacklo_pd(a0, a1), t1 = _mm256_unpackhi_pd(a0, a1);
  const __m256d t2 = _mm256_unpacklo_pd(a2, a3), t3 = _mm256_unpackhi_pd(a2, a3);
  const __m256d u0 = _mm256_unpacklo_pd(a4, a5), u1 = _mm256_unpackhi_pd(a4, a5);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[2] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[4] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[6] = _mm256_permute2f128_pd(t1, t3, 0x31);
  out[1] = _mm256_permute2f128_pd(u0, z, 0x20);
  out[3] = _mm256_permute2f128_pd(u1, z, 0x20);
  out[5] = _mm256_permute2f128_pd(u0, z, 0x21);
  out[7] = _mm256_permute2f128_pd(u1, z, 0x21);
}
#endif

template <bool TQ>
void scatter(const entrain::dem::detail::PairPassArgs& a) {
  std::size_t k = 0;
#if defined(__AVX512F__)
  entrain::dem::detail::PairPassArgs::Run& r = *a.run;
  double* __restrict F = a.F;
  __m512d sum = _mm512_loadu_pd(r.sum);
  alignas(64) double spare[8][8] = {};
  for (; k + 8 <= a.n; k += 8) {
    __m512d li[8], lj[8];
    lines8(a.fx + k, a.fy + k, a.fz + k, TQ ? a.tix + k : nullptr, TQ ? a.tiy + k : nullptr,
           TQ ? a.tiz + k : nullptr, false, li);
    lines8(a.fx + k, a.fy + k, a.fz + k, TQ ? a.tjx + k : nullptr, TQ ? a.tjy + k : nullptr,
           TQ ? a.tjz + k : nullptr, true, lj);
    for (int l = 0; l < 8; ++l) {
      const std::int32_t i = a.I[k + l], j = a.J[k + l];
      // Branch-free (a run is ~2-4 pairs, so the branch would be mispredicted often): the sum
      // goes to the grain whose run ends, else to this lane's spare line.
      const bool ends = i != r.cur;
      double* fc = ends && r.cur >= 0 ? F + 8 * static_cast<std::ptrdiff_t>(r.cur) : spare[l];
      _mm512_storeu_pd(fc, _mm512_add_pd(_mm512_loadu_pd(fc), sum));
      sum = _mm512_maskz_mov_pd(static_cast<__mmask8>(ends ? 0x00 : 0xff), sum);
      r.cur = i;
      sum = _mm512_add_pd(sum, li[l]);
      double* fj = F + 8 * static_cast<std::ptrdiff_t>(j);
      _mm512_storeu_pd(fj, _mm512_add_pd(_mm512_loadu_pd(fj), lj[l]));
    }
  }
  _mm512_storeu_pd(r.sum, sum);
#elif defined(__AVX2__)
  entrain::dem::detail::PairPassArgs::Run& r = *a.run;
  double* __restrict F = a.F;
  __m256d sum_lo = _mm256_loadu_pd(r.sum), sum_hi = _mm256_loadu_pd(r.sum + 4);
  alignas(32) double spare[4][8] = {};
  for (; k + 4 <= a.n; k += 4) {
    __m256d li[8], lj[8];
    lines4(a.fx + k, a.fy + k, a.fz + k, TQ ? a.tix + k : nullptr, TQ ? a.tiy + k : nullptr,
           TQ ? a.tiz + k : nullptr, false, li);
    lines4(a.fx + k, a.fy + k, a.fz + k, TQ ? a.tjx + k : nullptr, TQ ? a.tjy + k : nullptr,
           TQ ? a.tjz + k : nullptr, true, lj);
    for (int l = 0; l < 4; ++l) {
      const std::int32_t i = a.I[k + l], j = a.J[k + l];
      const bool ends = i != r.cur;  // branch-free, as the AVX-512 version
      double* fc = ends && r.cur >= 0 ? F + 8 * static_cast<std::ptrdiff_t>(r.cur) : spare[l];
      _mm256_storeu_pd(fc, _mm256_add_pd(_mm256_loadu_pd(fc), sum_lo));
      _mm256_storeu_pd(fc + 4, _mm256_add_pd(_mm256_loadu_pd(fc + 4), sum_hi));
      const __m256d keep = _mm256_castsi256_pd(_mm256_set1_epi64x(ends ? 0 : -1));
      sum_lo = _mm256_and_pd(sum_lo, keep);
      sum_hi = _mm256_and_pd(sum_hi, keep);
      r.cur = i;
      sum_lo = _mm256_add_pd(sum_lo, li[2 * l]);
      sum_hi = _mm256_add_pd(sum_hi, li[2 * l + 1]);
      double* fj = F + 8 * static_cast<std::ptrdiff_t>(j);
      _mm256_storeu_pd(fj, _mm256_add_pd(_mm256_loadu_pd(fj), lj[2 * l]));
      _mm256_storeu_pd(fj + 4, _mm256_add_pd(_mm256_loadu_pd(fj + 4), lj[2 * l + 1]));
    }
  }
  _mm256_storeu_pd(r.sum, sum_lo);
  _mm256_storeu_pd(r.sum + 4, sum_hi);
#endif
  scatter_scalar<TQ>(a, k);
}

#if defined(__AVX512F__)
// Pairs apart are 30-40% of a dense bed's list (the skin): with AVX-512 the block is compacted
// to the pairs in contact before the rest is gathered and computed. The test is the pass's own
// (same operations on the same values), so the compacted pass sees exactly the pairs that the
// full one would compute; the others forget their history as in the scalar kernel and exert
// nothing, so skipping their zero forces changes no sum.
template <bool ROT, bool FRIC>
void pass_body(const entrain::dem::detail::PairPassArgs& a) {
  const std::size_t S = a.gs, n = a.n;
  double* __restrict G = a.G;
  std::int32_t* __restrict Ic = a.Gi;
  std::int32_t* __restrict Jc = a.Gi + S;
  double* const H[6] = {G + kGhist * S,       G + (kGhist + 1) * S, G + (kGhist + 2) * S,
                        G + (kGhist + 3) * S, G + (kGhist + 4) * S, G + (kGhist + 5) * S};
  const __m512d Lx = _mm512_set1_pd(a.Lx), Ly = _mm512_set1_pd(a.Ly);
  const __m512d hLx = _mm512_set1_pd(a.hLx), hLy = _mm512_set1_pd(a.hLy);
  const __m512d mhLx = _mm512_set1_pd(-a.hLx), mhLy = _mm512_set1_pd(-a.hLy);
  __mmask8 masks[16];      // contacts among each group's 8 pairs
  std::size_t first[16];   // and the place of its first in the compacted rows
  std::size_t m = 0;       // pairs in contact so far
  for (std::size_t k = 0; k < n; k += 8) {
    const std::size_t nl = n - k < 8 ? n - k : 8;
    const __mmask8 valid = static_cast<__mmask8>((1u << nl) - 1u);
    const std::int32_t* ii = a.I + k;
    const std::int32_t* jj = a.J + k;
    std::int32_t ip[8], jp[8];
    if (nl < 8) {  // a short last group: the missing lanes point at lane 0's grains
      for (std::size_t l = 0; l < 8; ++l) {
        ip[l] = ii[l < nl ? l : 0];
        jp[l] = jj[l < nl ? l : 0];
      }
      ii = ip;
      jj = jp;
    }
    __m512d r[8];  // xj yj zj rj xi yi zi ri
    transpose_lines_to<4, 0>(a.A, jj, r);
    transpose_lines_to<4, 0>(a.A, ii, r + 4);
    // As pass_rows: d = x_j - x_i wrapped on periodic axes, touch = |d|^2 < (R_i + R_j)^2.
    const __m512d dx0 = _mm512_sub_pd(r[0], r[4]), dy0 = _mm512_sub_pd(r[1], r[5]);
    const __m512d dz = _mm512_sub_pd(r[2], r[6]);
    __m512d dx = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(dx0, mhLx, _CMP_LT_OQ), dx0,
                                      _mm512_add_pd(dx0, Lx));
    dx = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(dx0, hLx, _CMP_GT_OQ), dx, _mm512_sub_pd(dx0, Lx));
    __m512d dy = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(dy0, mhLy, _CMP_LT_OQ), dy0,
                                      _mm512_add_pd(dy0, Ly));
    dy = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(dy0, hLy, _CMP_GT_OQ), dy, _mm512_sub_pd(dy0, Ly));
    const __m512d r2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __m512d rs = _mm512_add_pd(r[7], r[3]);
    const __mmask8 t = _mm512_cmp_pd_mask(r2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ) & valid;
    // Compact the contacts: their grain rows, history and indices.
    for (int c = 0; c < 8; ++c) _mm512_storeu_pd(G + c * S + m, _mm512_maskz_compress_pd(t, r[c]));
    double* const hist[4] = {a.HX + k, a.HY + k, a.HZ + k, a.FN + k};
    __m512d h[4];
    for (int c = 0; c < 4; ++c) {
      h[c] = _mm512_maskz_loadu_pd(valid, hist[c]);
      _mm512_storeu_pd(H[c] + m, _mm512_maskz_compress_pd(t, h[c]));
    }
    _mm512_storeu_pd(H[4] + m, _mm512_maskz_compress_pd(t, _mm512_maskz_loadu_pd(valid, a.KN + k)));
    _mm512_storeu_pd(H[5] + m, _mm512_maskz_compress_pd(t, _mm512_maskz_loadu_pd(valid, a.SQ + k)));
    const __m256i iv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ii));
    const __m256i jv = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(jj));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(Ic + m), _mm256_maskz_compress_epi32(t, iv));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(Jc + m), _mm256_maskz_compress_epi32(t, jv));
    // Pairs apart forget their history, when some of it is non-zero (as the scalar kernel).
    const __m512d zero = _mm512_setzero_pd();
    const __mmask8 some = _mm512_cmp_pd_mask(h[0], zero, _CMP_NEQ_UQ) |
                          _mm512_cmp_pd_mask(h[1], zero, _CMP_NEQ_UQ) |
                          _mm512_cmp_pd_mask(h[2], zero, _CMP_NEQ_UQ) |
                          _mm512_cmp_pd_mask(h[3], zero, _CMP_NEQ_UQ);
    const __mmask8 forget = static_cast<__mmask8>(some & ~t & valid);
    if (forget)  // rare: only in the step a contact opens
      for (int c = 0; c < 4; ++c) _mm512_mask_storeu_pd(hist[c], forget, zero);
    masks[k / 8] = t;
    first[k / 8] = m;
    m += static_cast<std::size_t>(__builtin_popcount(t));
  }
  // Pad the compacted indices to whole groups with a valid grain, for the line gathers.
  for (std::size_t c = m; c < ((m + 7) & ~std::size_t(7)); ++c) {
    Ic[c] = a.I[0];
    Jc[c] = a.J[0];
  }
  entrain::dem::detail::PairPassArgs b = a;
  b.I = Ic;
  b.J = Jc;
  b.n = m;
  b.HX = H[0];
  b.HY = H[1];
  b.HZ = H[2];
  b.FN = H[3];
  b.KN = H[4];
  b.SQ = H[5];
  const std::size_t mg = (m + 7) & ~std::size_t(7);
  for (std::size_t k = 0; k < mg; k += 8) gather_velocities<ROT>(a.B, Ic + k, Jc + k, G + k, S);
  pass_rows<ROT, FRIC>(b);
  // The contacts' new history back to their pairs (expanded into the lanes they came from).
  double* const hist[4] = {a.HX, a.HY, a.HZ, a.FN};
  for (std::size_t k = 0; k < n; k += 8) {
    const __mmask8 t = masks[k / 8];
    for (int c = 0; c < 4; ++c)
      _mm512_mask_storeu_pd(hist[c] + k, t,  // H[c] has rows after it: 8 loads stay inside
                            _mm512_maskz_expand_pd(t, _mm512_loadu_pd(H[c] + first[k / 8])));
  }
  scatter<ROT && FRIC>(b);
}
#else
template <bool ROT, bool FRIC>
void pass_body(const entrain::dem::detail::PairPassArgs& a) {
  gather<ROT>(a);
  pass_rows<ROT, FRIC>(a);
  scatter<ROT && FRIC>(a);
}
#endif

entrain::dem::detail::PairPassFn pass_table(int code) {
  switch (code) {
    case 0: return &pass_body<false, false>;
    case 1: return &pass_body<false, true>;
    case 2: return &pass_body<true, false>;
    default: return &pass_body<true, true>;
  }
}
