// The force pass: the pair list split between threads (partition), the grain state packed for
// the pair kernels, the scalar and the vectorised pair passes, the reduction of the threads'
// buffers, the wall pass, gravity and the external forces, switched by the effects. Both pair
// passes evaluate the one contact law of dem/contact/; compiled with -ffp-contract=off, as the
// vectorised pass is (dem/CMakeLists.txt), so that they give bit-identical forces.
#include <algorithm>
#include <cmath>
#include <limits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/contact/bond.hpp"
#include "dem/contact/coefficients.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/contact/normal.hpp"
#include "dem/contact/tangential.hpp"
#include "dem/core/engine_impl.hpp"
#include "dem/core/parallel.hpp"

namespace entrain::dem {

namespace {

/// Pairs per block of the vectorised pass: the block's results (9 doubles a pair) stay in L1.
constexpr std::size_t kBlock = 128;
static_assert(kBlock % 8 == 0 && kBlock <= detail::kMaxPassBlock, "the pass's groups of 8");

contact::LawConstants law_of(const Material& m) {
  return contact::law_constants(m.damping_normal, m.stiffness_ratio, m.damping_tangential,
                                m.friction);
}

/// Periodic lengths of the box and their halves (+inf on an axis that is not periodic).
struct PeriodicImage {
  double Lx, Ly, hLx, hLy;
};

PeriodicImage periodic_image(const Box& b) {
  const bool perx = b.x_lo == Boundary::periodic, pery = b.y_lo == Boundary::periodic;
  PeriodicImage im;
  im.Lx = b.hi.x - b.lo.x;
  im.Ly = b.hi.y - b.lo.y;
  im.hLx = perx ? 0.5 * im.Lx : std::numeric_limits<double>::infinity();
  im.hLy = pery ? 0.5 * im.Ly : std::numeric_limits<double>::infinity();
  return im;
}

}  // namespace

void Engine::Impl::partition() {
  const int T = thread_count();
  tbuf.resize(T);
  const std::size_t np = active_end();
  for (int t = 0; t < T; ++t) {
    ThreadBuf& tb = tbuf[t];
    tb.pair_begin = np * t / T;
    tb.pair_end = np * (t + 1) / T;
    std::int32_t lo = std::numeric_limits<std::int32_t>::max(), hi = 0;
    for (std::size_t k = tb.pair_begin; k < tb.pair_end; ++k) {
      lo = std::min(lo, pairs.i[k]);
      hi = std::max(hi, pairs.j[k] + 1);
    }
    if (lo > hi) lo = hi = 0;
    tb.lo = lo;
    tb.hi = hi;
    tb.f.assign(8 * static_cast<std::size_t>(hi - lo), 0.0);
  }
}

void Engine::Impl::pack() {
  const std::size_t n = p.size();
  pk_a.resize(4 * n);
  pk_b.resize(8 * n);
  double* __restrict a = pk_a.data();
  double* __restrict b = pk_b.data();
  const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    a[4 * i + 0] = p.x[i];
    a[4 * i + 1] = p.y[i];
    a[4 * i + 2] = p.z[i];
    a[4 * i + 3] = p.radius[i];
    b[8 * i + 0] = p.vx[i];
    b[8 * i + 1] = p.vy[i];
    b[8 * i + 2] = p.vz[i];
    b[8 * i + 3] = p.wx[i];
    b[8 * i + 4] = p.wy[i];
    b[8 * i + 5] = p.wz[i];
    b[8 * i + 6] = 0.0;
    b[8 * i + 7] = 0.0;
  }
}

/// A bonded pair's breaking test (bond.hpp); a broken bond is recorded at the contact point.
bool Engine::Impl::bond_breaks(const contact::Coefficients& co, const contact::PairContact& c,
                               const double* xi, double hx, double hy, double hz,
                               std::uint64_t id_i, std::uint64_t id_j, const KernelOut& o) const {
  double fb = 0.0;
  const contact::BondCheck bc =
      contact::check_bond(co, c.delta, hx, hy, hz, cfg.bond_strength_N, fb);
  if (bc == contact::BondCheck::intact) return false;
  const Vec3 at{xi[0] + c.ai * c.nx, xi[1] + c.ai * c.ny, xi[2] + c.ai * c.nz};
  const BondBreak mode = bc == contact::BondCheck::tension ? BondBreak::tension : BondBreak::shear;
  o.broken->push_back(broken_bond(id_i, id_j, at, time, steps, mode, fb));
  return true;
}

/// The scalar pair pass, the reference (and the only pass with bonds): the contact law per
/// listed pair, in list order.
template <bool ROT, bool FRIC, bool BOND>
void Engine::Impl::pair_kernel(std::size_t kb, std::size_t ke, const KernelOut& o) {
  const PeriodicImage im = periodic_image(cfg.box);
  const contact::LawConstants law = law_of(cfg.material);
  const double h = dt;
  const double* __restrict A = pk_a.data();
  const double* __restrict B = pk_b.data();
  double* __restrict F = o.f - 8 * static_cast<std::ptrdiff_t>(o.off);
  PairList& P = pairs;
  // The list is sorted by i: grain i's force and torque are summed in registers over its run
  // of pairs and written once (halves the read-modify-write traffic of the scatter).
  std::int32_t cur = -1;
  double ax = 0.0, ay = 0.0, az = 0.0, bx = 0.0, by = 0.0, bz = 0.0;
  auto flush = [&] {
    if (cur < 0) return;
    double* __restrict fc = F + 8 * static_cast<std::ptrdiff_t>(cur);
    fc[0] += ax;
    fc[1] += ay;
    fc[2] += az;
    fc[3] += bx;
    fc[4] += by;
    fc[5] += bz;
    ax = ay = az = bx = by = bz = 0.0;
  };
  for (std::size_t k = kb; k < ke; ++k) {
    std::uint32_t& flags = P.flags[k];
    double &qhx = P.hx[k], &qhy = P.hy[k], &qhz = P.hz[k], &qfn = P.fn[k];
    const std::int32_t i = P.i[k], j = P.j[k];
    if (i != cur) {
      flush();
      cur = i;
    }
    const double* __restrict ai4 = A + 4 * static_cast<std::ptrdiff_t>(i);
    const double* __restrict aj4 = A + 4 * static_cast<std::ptrdiff_t>(j);
    const double dx = contact::minimum_image(aj4[0] - ai4[0], im.Lx, im.hLx);
    const double dy = contact::minimum_image(aj4[1] - ai4[1], im.Ly, im.hLy);
    const double dz = aj4[2] - ai4[2];
    const double r2 = dx * dx + dy * dy + dz * dz;
    bool bonded = BOND && (flags & kBonded);
    if (!contact::touching(r2, ai4[3], aj4[3]) && !bonded) {
      // Apart: forget the history (written only when there is one, to keep lines clean).
      if (qfn != 0.0 || qhx != 0.0 || qhy != 0.0 || qhz != 0.0) qhx = qhy = qhz = qfn = 0.0;
      continue;
    }
    const contact::PairContact c = contact::pair_contact(dx, dy, dz, r2, ai4[3], aj4[3]);
    double vrx, vry, vrz;
    contact::pair_contact_velocity<ROT>(B + 8 * static_cast<std::ptrdiff_t>(i),
                                        B + 8 * static_cast<std::ptrdiff_t>(j), 1, c, vrx, vry, vrz);
    const double vn = contact::normal_velocity(vrx, vry, vrz, c.nx, c.ny, c.nz);
    const contact::Coefficients co = contact::coefficients(law, P.kn[k], P.sq[k]);
    const double Fn = contact::normal_force(co.kn, co.cn, c.delta, vn);
    double ftx = 0.0, fty = 0.0, ftz = 0.0;
    if (FRIC || BOND) {
      double hx = qhx, hy = qhy, hz = qhz, vtx, vty, vtz;
      contact::advance_spring<true>(hx, hy, hz, vrx, vry, vrz, vn, c.nx, c.ny, c.nz, h, vtx, vty,
                                    vtz);
      if (BOND && bonded && bond_breaks(co, c, ai4, hx, hy, hz, p.id[i], p.id[j], o)) {
        flags &= ~kBonded;
        bonded = false;
        if (c.delta < 0.0) {
          qhx = qhy = qhz = qfn = 0.0;
          continue;
        }
      }
      if (bonded) {
        contact::spring_force(co.ks, co.cs, hx, hy, hz, vtx, vty, vtz, ftx, fty, ftz);
      } else if (FRIC) {
        contact::tangential_force(co.ks, co.cs, contact::coulomb_limit(law.mu, Fn), hx, hy, hz,
                                  vtx, vty, vtz, ftx, fty, ftz);
      } else {
        hx = hy = hz = 0.0;
      }
      qhx = hx;
      qhy = hy;
      qhz = hz;
    }
    qfn = Fn;
    double Fx, Fy, Fz;
    contact::force_on_i(Fn, c.nx, c.ny, c.nz, ftx, fty, ftz, Fx, Fy, Fz);
    double* __restrict fj = F + 8 * static_cast<std::ptrdiff_t>(j);
    ax += Fx;
    ay += Fy;
    az += Fz;
    fj[0] -= Fx;
    fj[1] -= Fy;
    fj[2] -= Fz;
    if (ROT && (FRIC || BOND)) {
      double cx, cy, cz;
      contact::torque_direction(c.nx, c.ny, c.nz, ftx, fty, ftz, cx, cy, cz);
      bx += c.ai * cx;
      by += c.ai * cy;
      bz += c.ai * cz;
      fj[3] += c.aj * cx;
      fj[4] += c.aj * cy;
      fj[5] += c.aj * cz;
    }
  }
  flush();
}

/// The same as pair_kernel<ROT, FRIC, false>, by blocks of pairs: the vectorised pass
/// (pair_pass.hpp) gathers, computes and scatters to grains in list order with grain i's run
/// summed first, exactly as pair_kernel sums (bit-identical results).
template <bool ROT, bool FRIC>
void Engine::Impl::pair_kernel_simd(std::size_t kb, std::size_t ke, const KernelOut& o,
                                    detail::PairPassFn pass, double* scratch,
                                    std::int32_t* iscratch) {
  const PeriodicImage im = periodic_image(cfg.box);
  detail::PairPassArgs a;
  a.A = pk_a.data();
  a.B = pk_b.data();
  a.Lx = im.Lx;
  a.Ly = im.Ly;
  a.hLx = im.hLx;
  a.hLy = im.hLy;
  a.law = law_of(cfg.material);
  a.dt = dt;
  double** const out[9] = {&a.fx, &a.fy, &a.fz, &a.tix, &a.tiy, &a.tiz, &a.tjx, &a.tjy, &a.tjz};
  for (std::size_t r = 0; r < 9; ++r) *out[r] = scratch + r * kBlock;
  a.G = scratch + 9 * kBlock;
  a.Gi = iscratch;
  a.gs = kBlock;
  a.F = o.f - 8 * static_cast<std::ptrdiff_t>(o.off);
  detail::PairPassArgs::Run run;
  a.run = &run;
  for (std::size_t k0 = kb; k0 < ke; k0 += kBlock) {
    a.I = pairs.i.data() + k0;
    a.J = pairs.j.data() + k0;
    a.HX = pairs.hx.data() + k0;
    a.HY = pairs.hy.data() + k0;
    a.HZ = pairs.hz.data() + k0;
    a.FN = pairs.fn.data() + k0;
    a.KN = pairs.kn.data() + k0;
    a.SQ = pairs.sq.data() + k0;
    a.n = std::min(kBlock, ke - k0);
    pass(a);
  }
  detail::flush_run(run, a.F);
}

/// Each grain sums the buffers of the threads whose range covers it, in thread order
/// (deterministic for a given thread count), and zeroes each line it has read (while the line
/// is in cache, instead of a second pass over it). Called inside the parallel region.
void Engine::Impl::reduce_thread_forces(std::size_t n) {
  const int T = static_cast<int>(tbuf.size());
#pragma omp for schedule(static)
  for (std::int64_t ii = 0; ii < static_cast<std::int64_t>(n); ++ii) {
    const auto i = static_cast<std::int32_t>(ii);
    double s[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (int u = 0; u < T; ++u) {
      ThreadBuf& b = tbuf[u];
      if (i < b.lo || i >= b.hi) continue;
      double* f = b.f.data() + 8 * static_cast<std::size_t>(i - b.lo);
      for (int c = 0; c < 6; ++c) s[c] += f[c];
      for (int c = 0; c < 8; ++c) f[c] = 0.0;
    }
    p.fx[i] = s[0];
    p.fy[i] = s[1];
    p.fz[i] = s[2];
    p.tx[i] = s[3];
    p.ty[i] = s[4];
    p.tz[i] = s[5];
  }
}

/// Splits the list into active and resting pairs and evaluates the resting ones, once, into
/// rest_f with the scalar pass (the reference, bit-identical to the vectorised one).
template <bool ROT, bool FRIC, bool BOND>
void Engine::Impl::evaluate_resting_pairs() {
  split_pairs();
  rest_f.assign(8 * p.size(), 0.0);
  rest_broken.clear();
  pair_kernel<ROT, FRIC, BOND>(n_active, pairs.size(), KernelOut{rest_f.data(), 0, &rest_broken});
  broken.insert(broken.end(), rest_broken.begin(), rest_broken.end());
  rest_dirty = false;
}

template <bool ROT, bool FRIC, bool BOND>
void Engine::Impl::contact_forces() {
  const std::size_t n = p.size();
  const int T = static_cast<int>(tbuf.size());
  // Bonded scenes (a different scene class) keep the scalar kernel.
  const detail::PairPassFn pass =
      BOND || kernel == PairKernel::scalar ? nullptr : detail::pair_pass(isa(), ROT, FRIC);
  pack();
  if (skip_resting && rest_dirty) evaluate_resting_pairs<ROT, FRIC, BOND>();
#pragma omp parallel num_threads(T) if (T > 1)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
#else
    const int t = 0;
#endif
    ThreadBuf& tb = tbuf[t];
    // tb.f is all zeros here: partition() fills it so, and the reduction zeroes what it read.
    tb.broken.clear();
    KernelOut o{tb.f.data(), tb.lo, &tb.broken};
    if (pass) {
      tb.scratch.resize((9 + detail::kPassRows) * kBlock);
      tb.iscratch.resize(detail::kPassIndexRows * kBlock);
      pair_kernel_simd<ROT, FRIC>(tb.pair_begin, tb.pair_end, o, pass, tb.scratch.data(),
                                  tb.iscratch.data());
    } else {
      pair_kernel<ROT, FRIC, BOND>(tb.pair_begin, tb.pair_end, o);
    }
#pragma omp barrier
    reduce_thread_forces(n);
  }
  for (const ThreadBuf& tb : tbuf) broken.insert(broken.end(), tb.broken.begin(), tb.broken.end());
  if (skip_resting) add_resting_forces();
}

void Engine::Impl::add_gravity() {
  const Vec3 g = cfg.gravity_m_s2;
  const std::size_t n = p.size();
  const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    p.fx[i] += p.mass[i] * g.x;
    p.fy[i] += p.mass[i] * g.y;
    p.fz[i] += p.mass[i] * g.z;
  }
}

void Engine::Impl::add_external_forces() {
  ForceView v;
  v.n = p.size();
  v.time_s = time + dt;
  v.id = p.id.data();
  v.radius = p.radius.data();
  v.mass = p.mass.data();
  v.x = p.x.data();
  v.y = p.y.data();
  v.z = p.z.data();
  v.vx = p.vx.data();
  v.vy = p.vy.data();
  v.vz = p.vz.data();
  v.wx = p.wx.data();
  v.wy = p.wy.data();
  v.wz = p.wz.data();
  v.frozen = p.frozen.data();
  v.fx = p.fx.data();
  v.fy = p.fy.data();
  v.fz = p.fz.data();
  v.tx = p.tx.data();
  v.ty = p.ty.data();
  v.tz = p.tz.data();
  for (auto& f : externals) f->add_forces(v);
}

void Engine::Impl::compute_forces() {
  const Effects& e = cfg.effects;
  const int code = (e.rotation ? 4 : 0) | (e.friction ? 2 : 0) | (e.bonds ? 1 : 0);
  switch (code) {
    case 0: contact_forces<false, false, false>(); break;
    case 1: contact_forces<false, false, true>(); break;
    case 2: contact_forces<false, true, false>(); break;
    case 3: contact_forces<false, true, true>(); break;
    case 4: contact_forces<true, false, false>(); break;
    case 5: contact_forces<true, false, true>(); break;
    case 6: contact_forces<true, true, false>(); break;
    default: contact_forces<true, true, true>(); break;
  }
  WallPassSettings ws;
  ws.law = law_of(cfg.material);
  ws.youngs_modulus_Pa = cfg.material.youngs_modulus_Pa;
  ws.dt_s = dt;
  ws.rotation = e.rotation;
  ws.friction = e.friction;
  ws.every_grain = kernel == PairKernel::scalar;
  ws.frozen_too = skip_resting;
  ws.threads = static_cast<int>(tbuf.size());
  wall_forces(walls, p, cfg.box, ws);
  if (e.gravity) add_gravity();
  if (e.external_forces && !externals.empty()) add_external_forces();
  forces_valid = true;
}

}  // namespace entrain::dem
