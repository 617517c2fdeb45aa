// Bonds (seed Eq. 4-5 bonded branch): tension and shear carried up to F_Phi and broken there,
// for good; no bond bookkeeping without cohesion.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

constexpr double kG = 9.8;

struct BreakResult {
  double applied_at_break_N = -1.0;  // external force when the bond broke
  double max_applied_intact_N = 0.0;  // largest force seen while the bond held
  BrokenBond bond;
  std::size_t bonds_after = 0;
};

// Grain a frozen, grain b touching it along +x; bond; pull b with a force ramp along dir.
BreakResult ramp(Vec3 dir, double F_phi_N, bool rotation) {
  EngineConfig cfg = free_space();
  cfg.effects.bonds = true;
  cfg.effects.rotation = rotation;
  cfg.bond_strength_N = F_phi_N;
  cfg.time_step.fraction = 0.05;
  Engine e(cfg);
  e.add_grain({kR, {0, 0, 0}, {}, {}, true});
  const auto b = e.add_grain({kR, {kD, 0, 0}, {}, {}});
  EXPECT_EQ(e.form_bonds(), 1u);
  // Ramp to 1.5 F_Phi over 2000 contact times: quasi-static.
  const double T = 2000 * e.contact_time_s();
  const double rate = 1.5 * F_phi_N / T;
  auto push = std::make_shared<PushForce>(b, Vec3{}, rate * dir);
  e.add_external_force(push);
  BreakResult r;
  while (e.time_s() < T) {
    e.step();
    if (!e.broken_bonds().empty()) {
      r.applied_at_break_N = norm(push->current(e.time_s()));
      r.bond = e.broken_bonds().front();
      break;
    }
    r.max_applied_intact_N = norm(push->current(e.time_s()));
  }
  e.run(100);
  r.bonds_after = e.bond_count();
  return r;
}

const double kStrengthsG[] = {1.0, 10.0, 50.0};

TEST(Bond, TensionBreaksAtFphi) {
  const double G = grain_mass(kD, 2650) * kG;
  for (double s : kStrengthsG) {
    const BreakResult r = ramp({1, 0, 0}, s * G, true);
    ASSERT_GT(r.applied_at_break_N, 0.0) << s << " G never broke";
    EXPECT_NEAR(r.applied_at_break_N, s * G, 0.01 * s * G);
    EXPECT_GT(r.max_applied_intact_N, 0.99 * s * G);  // carried the load, not broken before
    EXPECT_EQ(r.bond.mode, BondBreak::tension);
    EXPECT_NEAR(r.bond.force_N, s * G, 0.01 * s * G);
    EXPECT_EQ(r.bonds_after, 0u);  // for good
  }
}

TEST(Bond, ShearBreaksAtFphi) {
  const double G = grain_mass(kD, 2650) * kG;
  for (double s : kStrengthsG) {
    const BreakResult r = ramp({0, 1, 0}, s * G, false);
    ASSERT_GT(r.applied_at_break_N, 0.0) << s << " G never broke";
    EXPECT_NEAR(r.applied_at_break_N, s * G, 0.01 * s * G);
    EXPECT_GT(r.max_applied_intact_N, 0.99 * s * G);
    EXPECT_EQ(r.bond.mode, BondBreak::shear);
    EXPECT_EQ(r.bonds_after, 0u);
  }
}

TEST(Bond, BrokenBondBehavesUnbondedAndRecordsPlace) {
  const double G = grain_mass(kD, 2650) * kG;
  const BreakResult r = ramp({1, 0, 0}, 5 * G, true);
  ASSERT_GT(r.applied_at_break_N, 0.0);
  // Breaking point: the contact point between the grains, near x = r.
  EXPECT_NEAR(r.bond.position_m.x, kR, 0.01 * kR);
  EXPECT_NEAR(r.bond.position_m.y, 0.0, 1e-9);
  EXPECT_GT(r.bond.time_s, 0.0);
}

TEST(Bond, WithoutCohesionNoBondBookkeeping) {
  EngineConfig cfg = free_space();
  Engine e(cfg);
  e.add_grain({kR, {0, 0, 0}, {}, {}});
  e.add_grain({kR, {kD * 0.999, 0, 0}, {}, {}});
  EXPECT_THROW(e.form_bonds(), ConfigError);
  e.run(10);
  EXPECT_EQ(e.bond_count(), 0u);
  EXPECT_TRUE(e.broken_bonds().empty());
}

}  // namespace
}  // namespace entrain::dem
