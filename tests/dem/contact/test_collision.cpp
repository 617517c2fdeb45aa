// Head-on collisions against the damped linear oscillator (docs/physics.md: c = 2 beta
// sqrt(m_eff k_n), harmonic-mean k_n for unequal grains) and energy conservation without damping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

struct HeadOnCase {
  double beta;
  double radius_ratio;  // r_b / r_a
  double speed_m_s;     // each grain, towards the other
};

// Reference: e = exp(-pi beta / sqrt(1 - beta^2)), t = pi / (omega0 sqrt(1 - beta^2)).
const HeadOnCase kHeadOn[] = {
    {0.2, 1.0, 0.1}, {0.05, 1.0, 0.5}, {0.5, 1.0, 0.05},
    {0.2, 2.0, 0.1}, {0.2, 3.0, 1.0},  {0.0, 1.0, 0.1}, {0.35, 1.5, 0.3},
};

struct Outcome {
  double restitution, duration_s, m_eff, k_n;
};

Outcome collide(const HeadOnCase& c) {
  EngineConfig cfg = free_space();
  cfg.material.damping_normal = c.beta;
  cfg.effects.friction = false;
  cfg.time_step.fraction = 1e-3;
  Engine e(cfg);
  const double ra = kR, rb = kR * c.radius_ratio;
  const double gap = 1e-6;
  const auto a = e.add_grain({ra, {-ra - gap, 0, 0}, {c.speed_m_s, 0, 0}, {}});
  const auto b = e.add_grain({rb, {rb + gap, 0, 0}, {-c.speed_m_s, 0, 0}, {}});
  const double v_in = 2.0 * c.speed_m_s;
  double t_start = -1.0, t_end = -1.0;
  for (int s = 0; s < 2000000 && t_end < 0.0; ++s) {
    e.step();
    const auto& p = e.particles();
    const std::size_t ia = e.index_of(a), ib = e.index_of(b);
    const double ov = ra + rb - (p.x[ib] - p.x[ia]);
    if (ov > 0.0 && t_start < 0.0) t_start = e.time_s() - 0.5 * e.dt_s();
    if (ov <= 0.0 && t_start >= 0.0) t_end = e.time_s() - 0.5 * e.dt_s();
  }
  const auto& p = e.particles();
  const double v_out = p.vx[e.index_of(b)] - p.vx[e.index_of(a)];
  const double ma = p.mass[e.index_of(a)], mb = p.mass[e.index_of(b)];
  return {v_out / v_in, t_end - t_start, contact::effective_mass(ma, mb),
          contact::pair_normal_stiffness(ra, rb, cfg.material.youngs_modulus_Pa)};
}

TEST(HeadOn, RestitutionAndDurationMatchDampedOscillator) {
  for (const auto& c : kHeadOn) {
    const Outcome o = collide(c);
    const double e_ref = contact::restitution(c.beta);
    const double t_ref = contact::contact_duration_s(o.m_eff, o.k_n, c.beta);
    EXPECT_NEAR(o.restitution, e_ref, 0.01 * e_ref) << "beta " << c.beta << " ratio " << c.radius_ratio;
    EXPECT_NEAR(o.duration_s, t_ref, 0.01 * t_ref) << "beta " << c.beta << " ratio " << c.radius_ratio;
  }
}

TEST(HeadOn, SeedDampingGivesRestitutionOfPoint53) {
  // beta_n = 0.2 (seed Table 1) read as a damping ratio: e = 0.5266 (value kept as data).
  EXPECT_NEAR(contact::restitution(0.2), 0.5266, 1e-4);
  const Outcome o = collide({0.2, 1.0, 0.3});
  EXPECT_NEAR(o.restitution, 0.5266, 0.005);
}

TEST(HeadOn, HarmonicMeanStiffnessForUnequalGrains) {
  const double E = 1e6;
  const double ka = common::kPi * 200e-6 * E / 4, kb = common::kPi * 600e-6 * E / 4;
  EXPECT_NEAR(contact::pair_normal_stiffness(100e-6, 300e-6, E), 2 * ka * kb / (ka + kb), 1e-12);
  EXPECT_NEAR(contact::pair_normal_stiffness(100e-6, 100e-6, E), 157.0796, 1e-3);  // pi d E / 4
}

// A gas of grains in a periodic box between a frictionless floor and lid (spring walls), no
// damping: kinetic energy between collisions equals the initial one over many collisions.
// (The "reflect" boundary is not used here: mirroring a grain that is in contact with another
// one moves it inside the contact and is not energy-conserving; docs/physics.md.)
TEST(Energy, ConservedWithoutDampingOverManyCollisions) {
  EngineConfig cfg;
  const double L = 8 * kD;
  cfg.box.lo = {0, 0, 0};
  cfg.box.hi = {L, L, L};
  cfg.box.z_lo = cfg.box.z_hi = Boundary::wall;
  cfg.effects.gravity = false;
  cfg.effects.friction = false;
  cfg.material.damping_normal = 0.0;
  cfg.time_step.fraction = 0.001;
  Engine e(cfg);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int ix = 0; ix < 4; ++ix)
    for (int iy = 0; iy < 4; ++iy)
      for (int iz = 0; iz < 2; ++iz)
        e.add_grain({kR, {(ix + 0.5) * 2 * kD, (iy + 0.5) * 2 * kD, (iz + 0.5) * 4 * kD},
                     {u(rng), u(rng), u(rng)}, {}});
  const double E0 = e.kinetic_energy_J();
  std::int64_t collisions = 0;
  std::size_t prev = 0;
  double worst = 0.0;
  for (int s = 0; s < 400000; ++s) {
    e.step();
    if (s % 20 == 0) {
      const std::size_t c = e.contact_count() + e.wall_contacts().size();
      if (c > prev) collisions += static_cast<std::int64_t>(c - prev);
      prev = c;
      if (c == 0) worst = std::max(worst, std::fabs(e.kinetic_energy_J() - E0) / E0);
    }
  }
  EXPECT_GT(collisions, 200);
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace entrain::dem
