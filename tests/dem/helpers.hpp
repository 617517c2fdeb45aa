// Small builders shared by the DEM tests.
#pragma once

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"
#include "dem/contact/normal.hpp"
#include "dem/core/engine.hpp"

namespace entrain::dem::testing {

constexpr double kD = 200e-6;  // grain diameter of the seed's smallest case, m
constexpr double kR = 0.5 * kD;

/// Open box far from everything, no gravity: isolated collisions.
inline EngineConfig free_space() {
  EngineConfig c;
  c.box.lo = {-0.01, -0.01, -0.01};
  c.box.hi = {0.01, 0.01, 0.01};
  c.box.x_lo = c.box.x_hi = c.box.y_lo = c.box.y_hi = Boundary::open;
  c.box.z_lo = c.box.z_hi = Boundary::open;
  c.effects.gravity = false;
  return c;
}

inline double grain_mass(double d, double rho) { return common::sphere_mass_kg(rho, d); }

/// The largest difference in height between the same grains of two engines (same ids, same
/// order: two runs of one bed).
inline double max_height_difference(const Engine& a, const Engine& b) {
  const ParticleStore& p = a.particles();
  const ParticleStore& q = b.particles();
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::fabs(p.z[i] - q.z[i]));
  return worst;
}

/// Force hook: a constant force on one grain (by id), optionally ramped linearly in time.
class PushForce : public ExternalForce {
 public:
  PushForce(std::uint64_t id, Vec3 f0, Vec3 rate_per_s = {}) : id_(id), f0_(f0), rate_(rate_per_s) {}
  void add_forces(const ForceView& v) override {
    for (std::size_t i = 0; i < v.n; ++i) {
      if (v.id[i] != id_) continue;
      const Vec3 f = current(v.time_s);
      v.fx[i] += f.x;
      v.fy[i] += f.y;
      v.fz[i] += f.z;
    }
  }
  Vec3 current(double t) const { return f0_ + t * rate_; }

 private:
  std::uint64_t id_;
  Vec3 f0_, rate_;
};

}  // namespace entrain::dem::testing
