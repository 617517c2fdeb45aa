// Body of the vectorised pair pass (pair_pass.hpp), included by pair_pass_{baseline,avx2,avx512}.cpp
// inside an anonymous namespace, so that each ISA's copy has internal linkage (no AVX-512 code
// can be picked by the linker for a baseline caller). It uses no library templates for the same
// reason: only builtins and plain loops.
//
// Every expression repeats the scalar kernel of engine.cpp (pair_kernel) operation for
// operation; the branches there become selects here. A select between a value and 1.0 (a
// skipped rescale) or between a value and the unchanged input is exact, so the results are
// bit-identical to the scalar kernel. Divisions and square roots are given safe operands in the
// lanes whose result is discarded, so no lane computes NaN or traps.

template <bool ROT, bool FRIC>
void pass_body(const entrain::dem::detail::PairPassArgs& a) {
  const double* __restrict A = a.A;
  const double* __restrict B = a.B;
  const std::int32_t* __restrict I = a.I;
  const std::int32_t* __restrict J = a.J;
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
  const double two_bn = a.two_bn, inv_kstar = a.inv_kstar, two_bs_sqrt = a.two_bs_sqrt;
  const double mu = a.mu, h = a.dt;
  const std::size_t n = a.n;
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const std::ptrdiff_t i = I[k], j = J[k];
    double dx = A[4 * j + 0] - A[4 * i + 0];
    double dy = A[4 * j + 1] - A[4 * i + 1];
    const double dz = A[4 * j + 2] - A[4 * i + 2];
    dx = dx > hLx ? dx - Lx : (dx < -hLx ? dx + Lx : dx);
    dy = dy > hLy ? dy - Ly : (dy < -hLy ? dy + Ly : dy);
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double Ri = A[4 * i + 3], Rj = A[4 * j + 3];
    const double rs = Ri + Rj;
    const bool touch = r2 < rs * rs;
    const double r = __builtin_sqrt(r2);
    const bool pos = r > 0.0;
    const double inv_r = 1.0 / (pos ? r : 1.0);
    const double nx = pos ? dx * inv_r : 0.0, ny = pos ? dy * inv_r : 0.0,
                 nz = pos ? dz * inv_r : 1.0;  // n points from i to j
    const double delta = rs - r;
    const double ai = Ri - 0.5 * delta, aj = Rj - 0.5 * delta;  // arms to the contact point
    double vrx = B[8 * i + 0] - B[8 * j + 0], vry = B[8 * i + 1] - B[8 * j + 1],
           vrz = B[8 * i + 2] - B[8 * j + 2];
    if (ROT) {
      const double sx = ai * B[8 * i + 3] + aj * B[8 * j + 3],
                   sy = ai * B[8 * i + 4] + aj * B[8 * j + 4],
                   sz = ai * B[8 * i + 5] + aj * B[8 * j + 5];
      vrx += sy * nz - sz * ny;
      vry += sz * nx - sx * nz;
      vrz += sx * ny - sy * nx;
    }
    const double vn = vrx * nx + vry * ny + vrz * nz;
    const double kn = KN[k];
    const double Fn = kn * delta + (two_bn * SQ[k]) * vn;
    double ftx = 0.0, fty = 0.0, ftz = 0.0;
    double hx = HX[k], hy = HY[k], hz = HZ[k];
    if (FRIC) {
      const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
      // rotate_history (tangential.hpp): drop the normal part, keep |h|.
      const double hn = hx * nx + hy * ny + hz * nz;
      const double old2 = hx * hx + hy * hy + hz * hz;
      const bool turn = hn != 0.0;  // hn != 0 implies old2 > 0
      const double x = hn * hn / (turn ? old2 : 1.0);
      const double s = x < 1e-4 ? 1.0 + x * (0.5 + 0.375 * x)
                                : (x < 1.0 ? 1.0 / __builtin_sqrt(x < 1.0 ? 1.0 - x : 1.0) : 0.0);
      hx = turn ? (hx - hn * nx) * s : hx;
      hy = turn ? (hy - hn * ny) * s : hy;
      hz = turn ? (hz - hn * nz) * s : hz;
      hx += vtx * h;
      hy += vty * h;
      hz += vtz * h;
      const double ks = kn * inv_kstar;
      const double cs = two_bs_sqrt * SQ[k];
      // tangential_force (tangential.hpp): trial force, Coulomb cap, spring shrunk to the cap.
      ftx = -ks * hx - cs * vtx;
      fty = -ks * hy - cs * vty;
      ftz = -ks * hz - cs * vtz;
      const double cap = mu * __builtin_fabs(Fn);
      const double f2 = ftx * ftx + fty * fty + ftz * ftz;
      const bool slide = !(f2 <= cap * cap);  // implies f2 > 0
      const double sf = slide ? cap / __builtin_sqrt(slide ? f2 : 1.0) : 1.0;
      ftx *= sf;
      fty *= sf;
      ftz *= sf;
      const double h2 = hx * hx + hy * hy + hz * hz;
      const bool shrink = slide && ks * ks * h2 > cap * cap;  // implies h2 > 0
      const double sh = shrink ? cap / (ks * __builtin_sqrt(shrink ? h2 : 1.0)) : 1.0;
      hx *= sh;
      hy *= sh;
      hz *= sh;
    }
    // Pairs apart forget their history (as the scalar kernel: zeroed only when some of it is
    // non-zero, which keeps the sign of a zero) and exert nothing (+0 added to a sum is exact).
    const double fn_in = FN[k], hx_in = HX[k], hy_in = HY[k], hz_in = HZ[k];
    const bool keep = fn_in == 0.0 && hx_in == 0.0 && hy_in == 0.0 && hz_in == 0.0;
    HX[k] = touch ? hx : (keep ? hx_in : 0.0);
    HY[k] = touch ? hy : (keep ? hy_in : 0.0);
    HZ[k] = touch ? hz : (keep ? hz_in : 0.0);
    FN[k] = touch ? Fn : (keep ? fn_in : 0.0);
    const double Fx = -Fn * nx + ftx, Fy = -Fn * ny + fty, Fz = -Fn * nz + ftz;
    Ox[k] = touch ? Fx : 0.0;
    Oy[k] = touch ? Fy : 0.0;
    Oz[k] = touch ? Fz : 0.0;
    if (ROT && FRIC) {
      const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
      Tix[k] = touch ? ai * cx : 0.0;
      Tiy[k] = touch ? ai * cy : 0.0;
      Tiz[k] = touch ? ai * cz : 0.0;
      Tjx[k] = touch ? aj * cx : 0.0;
      Tjy[k] = touch ? aj * cy : 0.0;
      Tjz[k] = touch ? aj * cz : 0.0;
    }
  }
}

entrain::dem::detail::PairPassFn pass_table(int code) {
  switch (code) {
    case 0: return &pass_body<false, false>;
    case 1: return &pass_body<false, true>;
    case 2: return &pass_body<true, false>;
    default: return &pass_body<true, true>;
  }
}
