#include "dem/experiment/aero_drag.hpp"

namespace entrain::dem::experiment {

AeroDrag::AeroDrag(fluid::WindProfile wind, fluid::Air air, fluid::AeroOptions opt,
                   double density_kg_m3, double lx_m, double ly_m)
    : wind_(std::move(wind)), air_(air), opt_(opt), density_(density_kg_m3), lx_(lx_m), ly_(ly_m) {}

void AeroDrag::add_forces(const ForceView& v) {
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
    const fluid::AeroForce f = fluid::aero_force(g, c, h_bed_, wind_, air_, opt_);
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
