// Periodic crossings (the neighbour list's minimum image and history carried over rebuilds):
// contacts, bonds and the tangential history survive a pair's crossing of the boundary.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

constexpr double kG = 9.8;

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
