// DEM hard cases: every case asserts finite state and bounded energy (no gain beyond the
// energy put in: initial kinetic + elastic + potential, plus the work of gravity accounted for
// in the potential).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/scene/scene.hpp"
#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

constexpr double kG = 9.8;

double total_energy(const Engine& e) {
  return e.kinetic_energy_J() + e.elastic_energy_J() + e.potential_energy_J();
}

bool all_finite(const Engine& e) {
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (double v : {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]})
      if (!std::isfinite(v)) return false;
  return true;
}

/// Runs steps, checking every `every` steps that the state is finite and the total energy
/// stays below E0 + slack (absolute, J). Returns the largest total energy seen.
double run_bounded(Engine& e, std::int64_t steps, double E0, double slack, int every = 200) {
  double worst = -1e300;
  for (std::int64_t s = 0; s < steps; ++s) {
    e.step();
    if (s % every == 0 || s + 1 == steps) {
      EXPECT_TRUE(all_finite(e)) << "non-finite at step " << e.step_count();
      const double E = total_energy(e);
      worst = std::max(worst, E);
      EXPECT_LE(E, E0 + slack) << "energy gain at step " << e.step_count();
      if (!all_finite(e) || E > E0 + slack) return worst;
    }
  }
  return worst;
}

EngineConfig bed_box(double nx_d, double ny_d, double nz_d) {
  EngineConfig c;
  c.box.lo = {0, 0, 0};
  c.box.hi = {nx_d * kD, ny_d * kD, nz_d * kD};
  c.box.z_lo = Boundary::wall;
  c.box.z_hi = Boundary::reflect;
  return c;
}

void deposit(Engine& e, int n, double zlo_d, double zhi_d, std::uint64_t seed, double dmin, double dmax,
             double vz = -0.3) {
  GeneratorSpec g;
  g.count = n;
  g.diameter_min_m = dmin;
  g.diameter_max_m = dmax;
  const Box& b = e.config().box;
  g.region_lo_m = {b.lo.x, b.lo.y, zlo_d * kD};
  g.region_hi_m = {b.hi.x, b.hi.y, zhi_d * kD};
  g.seed = seed;
  g.velocity_m_s = {0, 0, vz};
  for (const auto& gi : generate_grains(g)) e.add_grain(gi);
}

/// A small deposited, calmed bed (KE tiny, v_max below the seed's calm criterion).
Engine calm_bed(EngineConfig cfg, int n, std::uint64_t seed, double dmin = kD, double dmax = kD) {
  Engine e(cfg);
  deposit(e, n, 0.6, 6.0, seed, dmin, dmax);
  const double calm = 2e-3 * std::sqrt(kG * kD);
  for (int k = 0; k < 80 && (k < 3 || e.max_speed_m_s() > calm); ++k) e.run(2500);
  return e;
}

TEST(DemHard, StiffContactsAtAutomaticDt) {
  EngineConfig cfg = bed_box(5, 5, 10);
  cfg.material.youngs_modulus_Pa = 1e8;  // 100 x default
  Engine e(cfg);
  deposit(e, 40, 0.6, 4.0, 1, kD, kD);
  EXPECT_NEAR(e.dt_s(), 0.05 * common::kPi * std::sqrt(0.5 * grain_mass(kD, 2650) / (common::kPi * kD * 1e8 / 4)),
              1e-15);
  const double E0 = total_energy(e);
  std::size_t seen = 0;
  for (int k = 0; k < 30; ++k) {
    run_bounded(e, 2000, E0, 1e-6 * std::fabs(E0));
    seen += e.contact_count() + e.wall_contacts().size();
  }
  EXPECT_GT(seen, 20u);  // collisions happened (short: t_c is 10 x shorter)
}

TEST(DemHard, LargestAllowedDt) {
  EngineConfig cfg = bed_box(5, 5, 10);
  cfg.time_step.fraction = TimeStepRule::max_fraction;
  Engine e(cfg);
  deposit(e, 50, 0.6, 5.0, 2, kD, kD);
  const double E0 = total_energy(e);
  run_bounded(e, 20000, E0, 1e-6 * std::fabs(E0));
  EXPECT_GT(e.contact_count() + e.wall_contacts().size(), 30u);
  // Head-on at the largest dt: still dissipative; the restitution is 0.64 instead of 0.527
  // (docs/physics.md: the half-step velocity in the dashpot is first order in dt).
  EngineConfig f = free_space();
  f.time_step.fraction = TimeStepRule::max_fraction;
  f.effects.friction = false;
  Engine h(f);
  h.add_grain({kR, {-kR - 1e-7, 0, 0}, {0.5, 0, 0}, {}});
  h.add_grain({kR, {kR + 1e-7, 0, 0}, {-0.5, 0, 0}, {}});
  h.run(200);
  const double e_out = (h.particles().vx[1] - h.particles().vx[0]) / 1.0;
  EXPECT_GT(std::fabs(e_out), 0.9 * contact::restitution(0.2));
  EXPECT_LT(std::fabs(e_out), 1.25 * contact::restitution(0.2));
}

TEST(DemHard, OverLargeDtRefusedWithClearError) {
  EngineConfig cfg = bed_box(5, 5, 10);
  cfg.time_step.dt_s = 0.25 * 1.8674e-5;
  Engine e(cfg);
  deposit(e, 10, 0.6, 5.0, 3, kD, kD);
  try {
    e.run(1);
    FAIL() << "accepted";
  } catch (const ConfigError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("time_step.dt_s"), std::string::npos) << m;
    EXPECT_NE(m.find("stable bound"), std::string::npos) << m;
    EXPECT_NE(m.find("force"), std::string::npos) << m;
  }
  EXPECT_EQ(e.step_count(), 0);
  // The scene parser refuses an over-large fraction naming the field.
  nlohmann::json j = nlohmann::json::parse(R"({"fraction": 0.5})");
  EXPECT_THROW(parse_time_step(j, "/time_step"), ConfigError);
}

// A calm bed bonded at all contacts, its bottom grains frozen, then gravity reversed: the bed
// hangs from the bonds (strong cohesion holds it) without energy gain.
void hanging_bed(double strength_G, std::size_t* broken, double* max_move_d) {
  EngineConfig cfg = bed_box(5, 5, 10);
  cfg.effects.bonds = true;
  const double G = grain_mass(kD, 2650) * kG;
  cfg.bond_strength_N = strength_G * G;
  Engine e = calm_bed(cfg, 70, 4);
  const std::size_t made = e.form_bonds();
  EXPECT_GT(made, 60u);
  const auto& p = e.particles();
  std::vector<std::uint64_t> ids(p.id.begin(), p.id.end());
  for (std::uint64_t id : ids)
    if (p.z[e.index_of(id)] < 0.8 * kD) e.set_frozen(id, true);
  std::vector<double> z0(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) z0[k] = p.z[e.index_of(ids[k])];
  e.set_gravity({0, 0, +kG});
  const double E0 = total_energy(e);
  run_bounded(e, 20000, E0, 1e-3 * std::fabs(E0));
  *broken = e.broken_bonds().size();
  double mv = 0.0;
  for (std::size_t k = 0; k < ids.size(); ++k) mv = std::max(mv, std::fabs(p.z[e.index_of(ids[k])] - z0[k]));
  *max_move_d = mv / kD;
}

TEST(DemHard, StrongCohesion50GHoldsUnderGravity) {
  std::size_t broken = 0;
  double mv = 0.0;
  hanging_bed(50.0, &broken, &mv);
  EXPECT_EQ(broken, 0u);
  EXPECT_LT(mv, 0.01);
}

TEST(DemHard, StrongCohesion1000GHoldsUnderGravity) {
  std::size_t broken = 0;
  double mv = 0.0;
  hanging_bed(1000.0, &broken, &mv);
  EXPECT_EQ(broken, 0u);
  EXPECT_LT(mv, 0.01);
}

TEST(DemHard, ViolentImpactBreaksBondsWithoutEnergyBlowUp) {
  EngineConfig cfg = bed_box(5, 5, 12);
  cfg.effects.bonds = true;
  cfg.bond_strength_N = 10 * grain_mass(kD, 2650) * kG;
  Engine e = calm_bed(cfg, 70, 5);
  const std::size_t made = e.form_bonds();
  ASSERT_GT(made, 60u);
  e.add_grain({kR, {2.5 * kD, 2.5 * kD, 9 * kD}, {0.3, 0.0, -8.0}, {}});  // 8 m/s projectile
  const double E0 = total_energy(e);
  run_bounded(e, 20000, E0, 1e-6 * std::fabs(E0), 50);
  EXPECT_GT(e.broken_bonds().size(), 3u);
  EXPECT_LT(e.kinetic_energy_J(), 0.5 * E0);
}

TEST(DemHard, OverlappingStartRelaxedWithoutEnergyBlowUp) {
  // Deep overlaps (up to 60% of d) relaxed geometrically before the run.
  EngineConfig cfg = bed_box(5, 5, 10);
  cfg.effects.gravity = false;
  Engine e(cfg);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 60; ++k)
    e.add_grain({kR, {5 * kD * u(rng), 5 * kD * u(rng), kD * (0.6 + 2.0 * u(rng))}, {}, {}});
  const double before = e.relax_overlaps(0.01, 2000);
  (void)before;
  double worst = 0.0;
  for (const ContactInfo& c : e.contacts()) worst = std::max(worst, c.overlap_m / kD);
  EXPECT_LE(worst, 0.0101);
  const double E0 = total_energy(e);
  run_bounded(e, 20000, E0, 1e-9 * std::fabs(E0) + 1e-15);
  EXPECT_LT(e.max_speed_m_s(), 0.5);
  // Moderate overlaps (10% of d) without relaxation: released, not amplified.
  Engine f(cfg);
  f.add_grain({kR, {2 * kD, 2 * kD, 2 * kD}, {}, {}});
  f.add_grain({kR, {2.9 * kD, 2 * kD, 2 * kD}, {}, {}});
  f.add_grain({kR, {2.45 * kD, 2.8 * kD, 2 * kD}, {}, {}});
  const double F0 = total_energy(f);
  EXPECT_GT(F0, 0.0);
  run_bounded(f, 20000, F0, 1e-9 * F0);
  EXPECT_EQ(f.contact_count(), 0u);  // separated
}

// Fast grains (1 m/s, 100 x the seed's calm speed, E = 100 x default so that collisions stay
// shallow) crossing the periodic faces many times, no damping, no friction: a contact missed or
// found late at the boundary would show as an energy jump (the spring starting at a deep
// overlap stores energy no work put there) or as a deep overlap.
TEST(DemHard, FastPeriodicCrossings) {
  EngineConfig cfg;
  const double L = 6 * kD;
  cfg.box.lo = {0, 0, 0};
  cfg.box.hi = {L, L, L};
  cfg.box.z_lo = cfg.box.z_hi = Boundary::wall;
  cfg.effects.gravity = false;
  cfg.effects.friction = false;
  cfg.material.youngs_modulus_Pa = 1e8;
  cfg.material.damping_normal = 0.0;
  Engine e(cfg);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double v = 1.0;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      e.add_grain({kR, {(k + 0.5) * 2 * kD, (l + 0.5) * 2 * kD, 3 * kD}, {v * u(rng), v * u(rng), 0.2 * v * u(rng)}, {}});
  const double E0 = total_energy(e);
  double deepest = 0.0, worst = 0.0;
  double travelled = 0.0;
  std::size_t brute_total = 0;
  for (int s = 0; s < 80000; ++s) {
    e.step();
    travelled += e.max_speed_m_s() * e.dt_s();
    if (s % 20 == 0) {
      for (const ContactInfo& c : e.contacts()) deepest = std::max(deepest, c.overlap_m / kD);
      ASSERT_TRUE(all_finite(e));
      // Every overlapping pair (minimum image, brute force) is a listed contact.
      const auto& p = e.particles();
      std::size_t brute = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
          dx -= L * std::nearbyint(dx / L);
          dy -= L * std::nearbyint(dy / L);
          const double dz = p.z[j] - p.z[i];
          if (dx * dx + dy * dy + dz * dz < 4 * kR * kR) ++brute;
        }
      ASSERT_EQ(brute, e.contact_count()) << "step " << e.step_count();
      brute_total += brute;
      if (e.contact_count() == 0 && e.wall_contacts().empty())
        worst = std::max(worst, std::fabs(e.kinetic_energy_J() - E0) / E0);
    }
  }
  EXPECT_GT(travelled / L, 5.0);  // the fastest grain crossed the box several times
  EXPECT_GT(brute_total, 20u);     // there were collisions to find
  EXPECT_LT(worst, 2e-3);          // Verlet's (omega dt)^2 per collision at dt = t_c / 20
  // Head-on at the largest relative speed 2 sqrt(2) v: delta_max = v_rel / omega_0 (about 0.26 d).
  const double m = grain_mass(kD, 2650), k = common::kPi * kD * 1e8 / 4;
  EXPECT_LT(deepest, 2.0 * std::sqrt(2.0) * v / std::sqrt(k / (0.5 * m)) / kD * 1.05);
}

TEST(DemHard, GrainsHittingTopWall) {
  for (Boundary top : {Boundary::wall, Boundary::reflect}) {
    EngineConfig cfg = bed_box(5, 5, 5);
    cfg.box.z_hi = top;
    Engine e(cfg);
    deposit(e, 20, 1.0, 4.5, 10, kD, kD, 1.0);  // launched upward at 1 m/s
    const double E0 = total_energy(e);
    double zmax = 0.0;
    for (int s = 0; s < 20000; ++s) {
      e.step();
      if (s % 10 == 0) {
        for (std::size_t i = 0; i < e.size(); ++i) zmax = std::max(zmax, e.particles().z[i] + kR);
        ASSERT_TRUE(all_finite(e));
        ASSERT_LE(total_energy(e), E0 + 1e-6 * std::fabs(E0)) << to_string(top);
      }
    }
    // Reflect: the surface never passes the lid. Wall: at most the undamped wall overlap
    // v / sqrt(k / m) of the launch speed.
    const double m = grain_mass(kD, 2650), k = common::kPi * kD * 1e6 / 4;
    const double allowed = top == Boundary::reflect ? 1e-12 : 1.0 / std::sqrt(k / m);
    EXPECT_LT(zmax, 5 * kD + allowed) << to_string(top);
    EXPECT_LT(e.max_speed_m_s(), 1.5);
  }
}

TEST(DemHard, PolydisperseBedSizeRatio3) {
  EngineConfig cfg = bed_box(6, 6, 12);
  Engine e(cfg);
  deposit(e, 80, 0.8, 10.0, 11, 0.5 * kD, 1.5 * kD);
  double dmin = 1.0, dmax = 0.0;
  for (double r : e.particles().radius) {
    dmin = std::min(dmin, 2 * r);
    dmax = std::max(dmax, 2 * r);
  }
  EXPECT_GT(dmax / dmin, 2.5);
  const double m = grain_mass(dmin, 2650);
  EXPECT_NEAR(e.contact_time_s(), common::kPi * std::sqrt(0.5 * m / (common::kPi * dmin * 1e6 / 4)), 1e-15);
  const double E0 = total_energy(e);
  run_bounded(e, 60000, E0, 1e-6 * std::fabs(E0));
  EXPECT_GT(e.contact_count() + e.wall_contacts().size(), 60u);
  EXPECT_LT(e.max_speed_m_s(), 0.2);
}

// A wind run may take every grain off a bed: the emptied engine must go on stepping and
// answering queries (it once looped forever sizing its cells from a zero cutoff).
TEST(DemHard, EngineEmptiedOfAllGrainsStillSteps) {
  Engine e = calm_bed(bed_box(4, 4, 8), 12, 7);
  std::vector<std::uint64_t> ids(e.particles().id.begin(), e.particles().id.end());
  const std::int64_t before = e.step_count();
  const double dt = e.dt_s(), t = e.time_s();
  e.remove_grains(ids);
  EXPECT_EQ(e.size(), 0u);
  EXPECT_EQ(e.contact_count(), 0u);
  e.run(3);
  EXPECT_EQ(e.step_count(), before + 3);
  // Time goes on by the last step (a wind run that strips the bed must reach its end).
  EXPECT_EQ(e.dt_s(), dt);
  EXPECT_NEAR(e.time_s(), t + 3 * dt, 1e-12 * t);
  EXPECT_EQ(e.kinetic_energy_J(), 0.0);
  GrainInit g;
  g.radius_m = 0.5 * kD;
  g.position_m = {2 * kD, 2 * kD, 4 * kD};
  e.add_grain(g);  // and refills
  e.run(3);
  EXPECT_EQ(e.size(), 1u);
}

}  // namespace
}  // namespace entrain::dem
