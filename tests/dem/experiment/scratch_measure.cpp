#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include "dem/experiment/aero_drag.hpp"
#include "dem/experiment/entrainment_case.hpp"
#include "dem/fluid/wind.hpp"
using namespace entrain::dem;
using namespace entrain::dem::experiment;
static CaseSpec small_case() {
  CaseSpec s;
  s.box_x_d = 8.0; s.box_y_d = 8.0; s.box_z_d = 20.0; s.grain_count = 600;
  s.insert_height_d = 18.0; s.bed_seed = 7;
  return s;
}
static void pct(const char* name, std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))]; };
  std::printf("%s: n=%zu p50=%.3g p90=%.3g p99=%.3g max=%.3g\n", name, v.size(), q(0.5), q(0.9), q(0.99), v.back());
}
TEST(Scratch, Noise) {
  const CaseSpec s = small_case();
  const PreparedBed bed = prepare_bed(s, ENTRAIN_EXP_TEST_CACHE);
  for (double u : {0.2, 0.4}) {
    Engine e = Engine::load_state(bed.state_path);
    { Effects eff = e.config().effects; eff.external_forces = true; e.set_effects(eff); }
    TimeStepRule r; r.fraction = s.dt_fraction; e.set_time_step(r);
    const double lx = 8 * s.diameter_m, ly = lx;
    const double hb = bed.stats.h_bed_m + e.config().box.lo.z;
    auto drag = std::make_shared<AeroDrag>(fluid::WindProfile::log_law(std::max(u, 1e-9), s.z0_d * s.diameter_m, s.kappa), s.air, s.aero, s.material.density_kg_m3, lx, ly);
    drag->set_h_bed(hb);
    if (u > 0) e.add_external_force(drag);
    const double g = 9.81, vref = std::sqrt(g * s.diameter_m);
    for (int chunk = 0; chunk < 4; ++chunk) {
      e.run(chunk == 0 ? 200 : 2000);
      const ParticleStore& p = e.particles();
      std::vector<double> F, V, Fs, Vs;
      for (size_t i = 0; i < p.size(); ++i) {
        const double mg = p.mass[i] * g;
        const double f = std::sqrt(p.fx[i]*p.fx[i]+p.fy[i]*p.fy[i]+p.fz[i]*p.fz[i]) / mg;
        const double v = std::sqrt(p.vx[i]*p.vx[i]+p.vy[i]*p.vy[i]+p.vz[i]*p.vz[i]) / vref;
        const bool surf = p.z[i] + p.radius[i] > hb;
        (surf ? Fs : F).push_back(f);
        (surf ? Vs : V).push_back(v);
      }
      std::printf("u*=%.2f t=%.4f s (steps %lld)\n", u, e.time_s(), (long long)e.step_count());
      pct("  |F|/mg interior", F); pct("  |v|/vref interior", V);
      pct("  |F|/mg surface", Fs); pct("  |v|/vref surface", Vs);
    }
    if (u > 0) {
      // drag alone on surface grains: evaluate on a copy with forces zero
      const ParticleStore& p = e.particles();
      ForceView v; std::vector<double> fx(p.size()), fy(p.size()), fz(p.size()), tx(p.size()), ty(p.size()), tz(p.size());
      v.n = p.size(); v.id = p.id.data(); v.radius = p.radius.data(); v.mass = p.mass.data();
      v.x = p.x.data(); v.y = p.y.data(); v.z = p.z.data(); v.vx = p.vx.data(); v.vy = p.vy.data(); v.vz = p.vz.data();
      v.wx = p.wx.data(); v.wy = p.wy.data(); v.wz = p.wz.data(); v.frozen = p.frozen.data();
      v.fx = fx.data(); v.fy = fy.data(); v.fz = fz.data(); v.tx = tx.data(); v.ty = ty.data(); v.tz = tz.data();
      drag->add_forces(v);
      std::vector<double> D;
      for (size_t i = 0; i < p.size(); ++i) if (fx[i] != 0) D.push_back(std::hypot(fx[i], fz[i]) / (p.mass[i] * g));
      pct("  drag/mg exposed", D);
    }
  }
}
