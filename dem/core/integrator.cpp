// Time integration: the time-step rule (t_c of the stiffest, lightest pair), velocity Verlet
// (half kick, drift, forces, half kick; seed Eq. 1-3), reflecting faces, and the checks that a
// step stayed faithful (finite positions, no grain outrunning the neighbour skin). Compiled
// with -ffp-contract=off (dem/CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/constants.hpp"
#include "dem/contact/normal.hpp"
#include "dem/core/engine_impl.hpp"
#include "dem/core/parallel.hpp"

namespace entrain::dem {

void Engine::Impl::update_dt() {
  const Material& m = cfg.material;
  double worst = std::numeric_limits<double>::infinity();  // min of m_eff / k_n
  const bool any_wall = walls.any();
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Grain with an equal grain: m/2 over pi d E / 4; with a wall: m over pi d E / 4. The
    // mixed pairs (harmonic-mean k_n) lie between these for one material.
    const double k = contact::wall_normal_stiffness(p.radius[i], m.youngs_modulus_Pa);
    worst = std::min(worst, 0.5 * p.mass[i] / k);
    if (any_wall) worst = std::min(worst, p.mass[i] / k);
  }
  // An emptied engine keeps its last contact time, so time still advances by the last step
  // (a wind run that strips the whole bed runs to its end instead of standing at dt = 0).
  if (p.size()) t_c = common::kPi * std::sqrt(worst);
  const TimeStepRule& r = cfg.time_step;
  if (r.dt_s > 0.0) {
    if (!r.force && t_c > 0.0 && r.dt_s > TimeStepRule::max_fraction * t_c * (1.0 + 1e-12)) {
      std::ostringstream s;
      s << "time_step.dt_s = " << r.dt_s << " s exceeds the stable bound "
        << TimeStepRule::max_fraction << " t_c = " << TimeStepRule::max_fraction * t_c
        << " s (t_c = pi sqrt(m_eff/k_n) = " << t_c
        << " s for the stiffest, lightest pair); lower it or set time_step.force";
      throw ConfigError(s.str());
    }
    dt = r.dt_s;
  } else {
    dt = r.fraction * t_c;
  }
  dt_dirty = false;
}

template <bool ROT>
void Engine::Impl::kick() {
  const double h = 0.5 * dt;
  const std::size_t n = p.size();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict im = p.inv_mass.data();
  const std::uint8_t* __restrict fr = p.frozen.data();
  const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double s = fr[i] ? 0.0 : h * im[i];
    vx[i] += s * fx[i];
    vy[i] += s * fy[i];
    vz[i] += s * fz[i];
  }
  if (ROT) {
    double* __restrict wx = p.wx.data();
    double* __restrict wy = p.wy.data();
    double* __restrict wz = p.wz.data();
    const double* __restrict tx = p.tx.data();
    const double* __restrict ty = p.ty.data();
    const double* __restrict tz = p.tz.data();
    const double* __restrict iI = p.inv_inertia.data();
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      const double s = fr[i] ? 0.0 : h * iI[i];
      wx[i] += s * tx[i];
      wy[i] += s * ty[i];
      wz[i] += s * tz[i];
    }
  }
}

/// x += v dt; returns max |x - x_ref|^2 and sets the max per-step displacement.
double Engine::Impl::drift(double& max_step2) {
  const std::size_t n = p.size();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict z = p.z.data();
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict rx = p.x_ref.data();
  const double* __restrict ry = p.y_ref.data();
  const double* __restrict rz = p.z_ref.data();
  double m2 = 0.0, v2max = 0.0;
  const int T = static_cast<int>(tbuf.size());
  const double h = dt;
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin) reduction(max : m2, v2max)
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += vx[i] * h;
    y[i] += vy[i] * h;
    z[i] += vz[i] * h;
    const double ex = x[i] - rx[i], ey = y[i] - ry[i], ez = z[i] - rz[i];
    m2 = std::max(m2, ex * ex + ey * ey + ez * ez);
    v2max = std::max(v2max, vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
  }
  max_step2 = v2max * dt * dt;
  reflect();
  return m2;
}

void Engine::Impl::reflect() {
  Boundary f[6];
  face_boundaries(cfg.box, f);
  for (int w = 0; w < 6; ++w) {
    if (f[w] != Boundary::reflect) continue;
    const int axis = w / 2;
    const bool upper = w & 1;
    double* pos = axis == 0 ? p.x.data() : axis == 1 ? p.y.data() : p.z.data();
    double* vel = axis == 0 ? p.vx.data() : axis == 1 ? p.vy.data() : p.vz.data();
    const double plane = face_plane(cfg.box, w);
    // The grain surface reflects at the plane: centre mirrored about plane -/+ r.
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = p.radius[i];
      if (upper) {
        const double lim = plane - r;
        if (pos[i] > lim) {
          pos[i] = 2.0 * lim - pos[i];
          if (vel[i] > 0.0) vel[i] = -vel[i];
        }
      } else {
        const double lim = plane + r;
        if (pos[i] < lim) {
          pos[i] = 2.0 * lim - pos[i];
          if (vel[i] < 0.0) vel[i] = -vel[i];
        }
      }
    }
  }
}

void Engine::Impl::prepare() {
  if (dt_dirty) update_dt();
  if (!list_valid) rebuild();
  if (!forces_valid) compute_forces();
}

void Engine::Impl::step() {
  prepare();
  if (p.size() == 0) {
    time += dt;
    ++steps;
    return;
  }
  const bool rot = cfg.effects.rotation;
  if (rot) kick<true>(); else kick<false>();
  double step2 = 0.0;
  const double m2 = drift(step2);
  stats.max_displacement_per_step_m = std::sqrt(step2);
  if (!std::isfinite(m2) || !std::isfinite(step2))
    throw RuntimeError("non-finite grain position at step " + std::to_string(steps + 1) +
                       " (t = " + std::to_string(time) + " s)");
  const bool outran = step2 > skin * skin;
  if (m2 > 0.25 * skin * skin) rebuild();
  compute_forces();
  if (rot) kick<true>(); else kick<false>();
  time += dt;
  ++steps;
  if (outran) throw_outran(step2);
  for (auto& o : observers) o->after_step(*owner);
}

/// The error of a step in which a grain moved more than the skin, naming the fastest grain.
void Engine::Impl::throw_outran(double step2) const {
  std::size_t worst = 0;
  double best = -1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (v2 > best) {
      best = v2;
      worst = i;
    }
  }
  std::ostringstream s;
  s << "grain " << p.id[worst] << " moved " << std::sqrt(step2) << " m in step " << steps
    << ", more than the neighbour skin " << skin
    << " m: contacts may be missed; lower the time step or raise skin_m";
  throw RuntimeError(s.str());
}

}  // namespace entrain::dem
