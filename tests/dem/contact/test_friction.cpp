// Tangential contact against analytics: rolling and slipping on an inclined plane, static
// friction of a pushed grain, no energy gain in grazing collisions, momentum conservation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

constexpr double kG = 9.8;
constexpr double kPi = common::kPi;

struct Incline {
  double theta_deg;
  bool rolls;  // tan(theta) < 7 mu / 2 (mu = 0.3: theta < 46.4 deg)
};
const Incline kInclines[] = {{10, true}, {20, true}, {40, true}, {50, false}, {60, false}};

// A sphere on a floor wall with gravity tilted by theta (the floor is the incline).
TEST(Incline, RollsBelowSlipsAboveTheFrictionLimit) {
  for (const Incline& c : kInclines) {
    const double th = c.theta_deg * kPi / 180.0;
    EngineConfig cfg = free_space();
    cfg.box.z_lo = Boundary::wall;
    cfg.box.lo.z = 0.0;
    cfg.effects.gravity = true;
    cfg.gravity_m_s2 = {kG * std::sin(th), 0.0, -kG * std::cos(th)};
    cfg.time_step.fraction = 0.02;
    Engine e(cfg);
    const double m = grain_mass(kD, cfg.material.density_kg_m3);
    const double kn = contact::wall_normal_stiffness(kR, cfg.material.youngs_modulus_Pa);
    const auto id = e.add_grain({kR, {0, 0, kR - m * kG * std::cos(th) / kn}, {}, {}});
    const double t1 = 2e-3, t2 = 6e-3;
    double v1 = 0.0;
    while (e.time_s() < t1) e.step();
    v1 = e.particles().vx[e.index_of(id)];
    const double ts1 = e.time_s();
    while (e.time_s() < t2) e.step();
    const auto& p = e.particles();
    const std::size_t i = e.index_of(id);
    const double a = (p.vx[i] - v1) / (e.time_s() - ts1);
    const double mu = cfg.material.friction;
    if (c.rolls) {
      const double a_ref = 5.0 / 7.0 * kG * std::sin(th);
      EXPECT_NEAR(a, a_ref, 0.01 * a_ref) << "theta " << c.theta_deg;
      // No slip at the contact point: v = omega r (omega_y > 0 rolls towards +x).
      EXPECT_NEAR(p.vx[i], p.wy[i] * kR, 1e-3 * p.vx[i]) << "theta " << c.theta_deg;
    } else {
      const double a_ref = kG * (std::sin(th) - mu * std::cos(th));
      EXPECT_NEAR(a, a_ref, 0.01 * a_ref) << "theta " << c.theta_deg;
      EXPECT_GT(p.vx[i] - p.wy[i] * kR, 0.05 * p.vx[i]) << "theta " << c.theta_deg;
    }
  }
}

// A grain in the pocket of four frozen bed grains, pushed sideways by an external force below
// the Coulomb and geometric limits, stays put; well above them it leaves the pocket.
double pocket_push(double force_over_weight) {
  EngineConfig cfg = free_space();
  cfg.effects.gravity = true;
  cfg.time_step.fraction = 0.05;
  Engine e(cfg);
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) e.add_grain({kR, {i * kD, j * kD, 0.0}, {}, {}, true});
  const double m = grain_mass(kD, cfg.material.density_kg_m3);
  const auto top = e.add_grain({kR, {0.5 * kD, 0.5 * kD, kR * std::sqrt(2.0)}, {}, {}});
  e.run(20000);  // settle in the pocket
  const auto& p = e.particles();
  const Vec3 x0{p.x[e.index_of(top)], p.y[e.index_of(top)], p.z[e.index_of(top)]};
  e.add_external_force(std::make_shared<PushForce>(top, Vec3{force_over_weight * m * kG, 0, 0}));
  e.run(40000);
  const std::size_t i = e.index_of(top);
  return norm(Vec3{p.x[i], p.y[i], p.z[i]} - x0);
}

TEST(StaticFriction, PushedGrainInBedPocketStaysBelowLimit) {
  EXPECT_LT(pocket_push(0.1), 1e-3 * kD);
  EXPECT_LT(pocket_push(0.3), 1e-3 * kD);
  EXPECT_GT(pocket_push(2.0), 0.5 * kD);
}

// A grain balanced on top of a frozen grain, rotation off: a sideways push below mu m g is held
// by the tangential spring (displacement ~ F / k_s), above it the grain slides.
double top_push(double force_over_mu_weight, double steps) {
  EngineConfig cfg = free_space();
  cfg.effects.gravity = true;
  cfg.effects.rotation = false;
  cfg.time_step.fraction = 0.05;
  Engine e(cfg);
  e.add_grain({kR, {0, 0, 0}, {}, {}, true});
  const double m = grain_mass(kD, cfg.material.density_kg_m3);
  const double kn = contact::pair_normal_stiffness(kR, kR, cfg.material.youngs_modulus_Pa);
  const auto top = e.add_grain({kR, {0, 0, kD - m * kG / kn}, {}, {}});
  e.run(5000);
  const double x0 = e.particles().x[e.index_of(top)];
  e.add_external_force(
      std::make_shared<PushForce>(top, Vec3{force_over_mu_weight * cfg.material.friction * m * kG, 0, 0}));
  e.run(static_cast<std::int64_t>(steps));
  return e.particles().x[e.index_of(top)] - x0;
}

TEST(StaticFriction, GrainOnGrainHeldBelowCoulombSlidesAbove) {
  const double ks = contact::pair_normal_stiffness(kR, kR, 1e6) / 3.0;
  const double m = grain_mass(kD, 2650);
  const double held = top_push(0.8, 20000);
  EXPECT_LT(std::fabs(held), 2.0 * 0.8 * 0.3 * m * kG / ks);  // spring stretch only
  EXPECT_GT(top_push(1.5, 20000), 100.0 * std::fabs(held));
}

// Oblique collisions with friction and spin never gain energy.
TEST(Grazing, NoEnergyGain) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double beta : {0.0, 0.2}) {
    for (double b_frac : {0.05, 0.3, 0.6, 0.9, 0.99}) {
      EngineConfig cfg = free_space();
      cfg.material.damping_normal = beta;
      cfg.material.damping_tangential = beta;
      cfg.time_step.fraction = 0.01;
      Engine e(cfg);
      const double b = b_frac * kD;
      e.add_grain({kR, {-kR - 1e-6, 0, 0}, {0.2, 0, 0}, {300 * u(rng), 300 * u(rng), 300 * u(rng)}});
      e.add_grain({kR, {kR + 1e-6, b, 0}, {-0.2, 0, 0}, {300 * u(rng), 300 * u(rng), 300 * u(rng)}});
      const double E0 = e.kinetic_energy_J();
      bool touched = false;
      double worst = 0.0;
      for (int s = 0; s < 200000; ++s) {
        e.step();
        const bool c = e.contact_count() > 0;
        touched = touched || c;
        worst = std::max(worst, (e.kinetic_energy_J() + e.elastic_energy_J() - E0) / E0);
        if (touched && !c) break;
      }
      EXPECT_TRUE(touched);
      // Inside the contact Verlet's energy error is ~(omega dt)^2 ~ 1e-4 at dt = t_c / 100.
      EXPECT_LT(worst, 1e-3) << "beta " << beta << " b/d " << b_frac;
      EXPECT_LE(e.kinetic_energy_J(), E0 * (1.0 + 1e-9));
    }
  }
}

// Frictional, damped, rotating grains in a box periodic in x and y (open in z, no gravity):
// linear momentum is conserved to round-off.
TEST(Momentum, ConservedInPeriodicBox) {
  EngineConfig cfg;
  const double L = 8 * kD;
  cfg.box.lo = {0, 0, 0};
  cfg.box.hi = {L, L, L};
  cfg.box.z_lo = cfg.box.z_hi = Boundary::open;
  cfg.effects.gravity = false;
  Engine e(cfg);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double scale = 0.0;
  for (int ix = 0; ix < 5; ++ix)
    for (int iy = 0; iy < 5; ++iy)
      for (int iz = 0; iz < 3; ++iz) {
        const Vec3 v{0.5 * u(rng), 0.5 * u(rng), 0.05 * u(rng)};
        e.add_grain({kR * (1.0 + 0.3 * u(rng)), {(ix + 0.5) * 1.6 * kD, (iy + 0.5) * 1.6 * kD, (iz + 0.5) * 1.4 * kD},
                     v, {1000 * u(rng), 1000 * u(rng), 1000 * u(rng)}});
      }
  for (std::size_t i = 0; i < e.size(); ++i) {
    const auto& p = e.particles();
    scale += p.mass[i] * std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  }
  const Vec3 P0 = e.momentum_kg_m_s();
  const double K0 = e.kinetic_energy_J();
  std::size_t contacts_seen = 0;
  for (int s = 0; s < 20000; ++s) {
    e.step();
    if (s % 100 == 0) contacts_seen += e.contact_count();
  }
  const Vec3 P1 = e.momentum_kg_m_s();
  EXPECT_GT(contacts_seen, 50u);
  EXPECT_LT(norm(P1 - P0), 1e-12 * scale);
  EXPECT_LT(e.kinetic_energy_J(), 0.9 * K0);  // the contacts did dissipate
}

}  // namespace
}  // namespace entrain::dem
