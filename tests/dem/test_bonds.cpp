// Bonds (seed Eq. 4-5 bonded branch): tension and shear carried up to F_Phi and broken there,
// for good; periodic crossing keeps contacts and bonds; no bond bookkeeping without cohesion.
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

// Two bonded grains (pair axis along x, straddling x = L at the start) drift across the periodic
// boundary three times at speed: the bond and the contact survive every crossing and rebuild.
TEST(Periodic, CrossingKeepsContactsAndBonds) {
  EngineConfig cfg;
  const double L = 10 * kD;
  cfg.box.lo = {0, 0, 0};
  cfg.box.hi = {L, L, L};
  cfg.box.z_lo = cfg.box.z_hi = Boundary::open;
  cfg.effects.gravity = false;
  cfg.effects.bonds = true;
  cfg.bond_strength_N = 1e-3;
  cfg.time_step.fraction = 0.05;
  Engine e(cfg);
  const Vec3 v{2.0, 0.5, 0.0};
  const auto a = e.add_grain({kR, {L - 1.2 * kR, 2 * kD, 2 * kD}, v, {}});
  const auto b = e.add_grain({kR, {L - 1.2 * kR + kD, 2 * kD, 2 * kD}, v, {}});  // across x = L
  ASSERT_EQ(e.form_bonds(), 1u);
  const double L_steps = 3.0 * L / (v.x * e.dt_s());  // three box lengths
  std::size_t min_contacts = 10, min_bonds = 10;
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(L_steps); ++s) {
    e.step();
    if (s % 10 == 0) {
      min_contacts = std::min(min_contacts, e.contact_count());
      min_bonds = std::min(min_bonds, e.bond_count());
    }
  }
  EXPECT_EQ(min_bonds, 1u);
  EXPECT_EQ(min_contacts, 1u);
  EXPECT_TRUE(e.broken_bonds().empty());
  EXPECT_GE(e.stats().neighbour_rebuilds, 3);  // the crossing went through list rebuilds
  const auto& p = e.particles();
  const double vx = p.vx[e.index_of(a)], vxb = p.vx[e.index_of(b)];
  EXPECT_NEAR(vx, v.x, 1e-9);
  EXPECT_NEAR(vxb, v.x, 1e-9);
}

// A grain resting on a frozen grain with its friction spring loaded keeps the spring (the
// tangential history) across the boundary and list rebuilds: the force it holds is unchanged.
TEST(Periodic, CrossingKeepsTangentialHistory) {
  EngineConfig cfg;
  const double L = 6 * kD;
  cfg.box.lo = {0, 0, -L};
  cfg.box.hi = {L, L, L};
  cfg.box.z_lo = cfg.box.z_hi = Boundary::open;
  cfg.effects.rotation = false;
  cfg.time_step.fraction = 0.05;
  Engine e(cfg);
  const double m = grain_mass(kD, 2650);
  const double kn = contact::pair_normal_stiffness(kR, kR, 1e6);
  e.add_grain({kR, {L - 0.2 * kR, L / 2, 0}, {}, {}, true});
  const auto top = e.add_grain({kR, {L - 0.2 * kR, L / 2, kD - m * kG / kn}, {}, {}});
  const double F = 0.5 * 0.3 * m * kG;  // half the Coulomb limit, along +x
  e.add_external_force(std::make_shared<PushForce>(top, Vec3{F, 0, 0}));
  e.run(20000);
  const auto& p = e.particles();
  const double x_before = p.x[e.index_of(top)];
  // Move both grains across x = L by shifting positions (a list rebuild with wrap follows).
  for (std::uint64_t id : {std::uint64_t{1}, top}) {
    const std::size_t i = e.index_of(id);
    e.set_position(id, {p.x[i] + 0.5 * kR, p.y[i], p.z[i]});
  }
  e.run(2000);
  const std::size_t i = e.index_of(top);
  double dx = p.x[i] - (x_before + 0.5 * kR);
  dx -= L * std::nearbyint(dx / L);
  EXPECT_LT(std::fabs(dx), 1e-3 * kD);  // held: the spring kept its load through the crossing
  EXPECT_LT(p.x[i], 0.5 * kD);          // it did cross
  EXPECT_EQ(e.contact_count(), 1u);
}

}  // namespace
}  // namespace entrain::dem
