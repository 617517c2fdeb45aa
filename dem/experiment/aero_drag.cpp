#include "dem/experiment/aero_drag.hpp"

#include <algorithm>
#include <optional>

namespace entrain::dem::experiment {

AeroDrag::AeroDrag(fluid::WindProfile wind, fluid::Air air, fluid::AeroOptions opt,
                   double density_kg_m3, double lx_m, double ly_m)
    : wind_(std::move(wind)), air_(air), opt_(opt), density_(density_kg_m3), lx_(lx_m), ly_(ly_m) {}

namespace {

// The profile with its speeds times f: the log law's u* (Eq. 10 is linear in u*), a table's
// speeds (a table scales linearly with u*, wind_run.cpp).
fluid::WindProfile scaled(const fluid::WindProfile& w, double f) {
  if (w.is_log_law()) return fluid::WindProfile::log_law(f * w.u_star_m_s(), w.z0_m(), w.kappa());
  return w.at_u_star(f, 1.0);
}

}  // namespace

void AeroDrag::set_ramp(double wind_start_s, double ramp_s) {
  ramp_start_s_ = wind_start_s;
  ramp_s_ = ramp_s;
}

double AeroDrag::speed_factor(double time_s) const {
  if (!(ramp_s_ > 0.0)) return 1.0;
  return std::clamp((time_s - ramp_start_s_) / ramp_s_, 0.0, 1.0);
}

void AeroDrag::add_forces(const ForceView& v) {
  const double f = speed_factor(v.time_s);
  std::optional<fluid::WindProfile> ramped;
  if (f < 1.0) ramped = scaled(wind_, f);
  const fluid::WindProfile& wind = ramped ? *ramped : wind_;
  // Candidates: unfrozen grains (and sleepers) whose top is above H_bed (Sec. 2.4 step 4).
  idx_.clear();
  for (std::size_t i = 0; i < v.n; ++i)
    if ((drag_frozen_ || !v.frozen[i]) && v.z[i] + v.radius[i] > h_bed_) idx_.push_back(i);
  std::vector<double> cut;
  if (opt_.shading) {
    sx_.resize(idx_.size());
    sy_.resize(idx_.size());
    sz_.resize(idx_.size());
    sr_.resize(idx_.size());
    for (std::size_t k = 0; k < idx_.size(); ++k) {
      const std::size_t i = idx_[k];
      sx_[k] = v.x[i];
      sy_[k] = v.y[i];
      sz_[k] = v.z[i];
      sr_[k] = v.radius[i];
    }
    cut = fluid::shaded_cut_heights(sx_, sy_, sz_, sr_, lx_, ly_, h_bed_, opt_.shading_slope);
  }
  std::size_t exposed = 0;
  for (std::size_t k = 0; k < idx_.size(); ++k) {
    const std::size_t i = idx_[k];
    fluid::GrainKinematics g;
    g.position_m = {v.x[i], v.y[i], v.z[i]};
    g.velocity_m_s = {v.vx[i], v.vy[i], v.vz[i]};
    g.radius_m = v.radius[i];
    g.mass_kg = v.mass[i];
    g.density_kg_m3 = density_;
    const double c = opt_.shading ? cut[k] : h_bed_;
    const fluid::AeroForce f = fluid::aero_force(g, c, h_bed_, wind, air_, opt_);
    if (f.exposure <= 0.0) continue;
    ++exposed;
    v.fx[i] += f.force_N[0];
    v.fy[i] += f.force_N[1];
    v.fz[i] += f.force_N[2];
    v.tx[i] += f.torque_N_m[0];
    v.ty[i] += f.torque_N_m[1];
    v.tz[i] += f.torque_N_m[2];
  }
  exposed_last_ = exposed;
}

}  // namespace entrain::dem::experiment
