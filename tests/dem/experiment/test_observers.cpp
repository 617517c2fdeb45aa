// The wind run's observers one by one, on engines of a few grains: path lengths, bond tally,
// rest detection, the adaptive step, and the steadiness test of the rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "dem/core/engine.hpp"
#include "dem/experiment/adaptive_step.hpp"
#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/bond_tally.hpp"
#include "dem/experiment/deep_grains.hpp"
#include "dem/experiment/path_lengths.hpp"
#include "dem/experiment/rest_detector.hpp"
#include "dem/experiment/steadiness.hpp"
#include "dem/experiment/step_motion.hpp"
#include "dem/experiment/takeoff_detector.hpp"
#include "dem/experiment/takeoff_launch.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;

namespace {

constexpr double kD = 200e-6;

// Grains far apart in a large periodic box without gravity: each moves at its own velocity.
Engine free_grains(const std::vector<Vec3>& velocities, std::vector<std::uint64_t>* ids = nullptr) {
  EngineConfig c;
  c.box.lo = {0.0, 0.0, 0.0};
  c.box.hi = {0.1, 0.1, 0.1};
  c.effects.gravity = false;
  Engine e(c);
  for (std::size_t i = 0; i < velocities.size(); ++i) {
    GrainInit g;
    g.radius_m = 0.5 * kD;
    g.position_m = {0.01 + 0.02 * static_cast<double>(i), 0.05, 0.05};
    g.velocity_m_s = velocities[i];
    const std::uint64_t id = e.add_grain(g);
    if (ids) ids->push_back(id);
  }
  return e;
}

TEST(PathLengths, IntegrateTheSpeedOfEachGrainAndFollowItThroughRemovals) {
  std::vector<std::uint64_t> id;
  Engine e = free_grains({{1e-3, 0.0, 0.0}, {0.0, 2e-3, 0.0}, {0.0, 0.0, 0.0}}, &id);
  auto path = std::make_shared<PathLengths>();
  e.add_observer(path);
  for (int k = 0; k < 10; ++k) e.step();
  const double t = e.time_s();
  EXPECT_NEAR(path->at_slot(e.index_of(id[0])), 1e-3 * t, 1e-12 * t);
  EXPECT_NEAR(path->at_slot(e.index_of(id[1])), 2e-3 * t, 1e-12 * t);
  EXPECT_EQ(path->at_slot(e.index_of(id[2])), 0.0);  // at rest
  e.remove_grain(id[0]);
  e.step();
  EXPECT_NEAR(path->at_slot(e.index_of(id[1])), 2e-3 * e.time_s(), 1e-12 * e.time_s());
  EXPECT_EQ(path->at_slot(e.index_of(id[2])), 0.0);
}

// Two overlapping grains without gravity, bonded with strength F_phi, moving apart at 2 v.
Engine bonded_pair(double strength_N, double v_m_s, std::uint64_t& a, std::uint64_t& b) {
  EngineConfig c;
  c.box.lo = {0.0, 0.0, 0.0};
  c.box.hi = {0.01, 0.01, 0.01};
  c.effects.gravity = false;
  c.effects.bonds = true;
  c.bond_strength_N = strength_N;
  Engine e(c);
  GrainInit g;
  g.radius_m = 0.5 * kD;
  g.position_m = {0.005, 0.005, 0.005};
  g.velocity_m_s = {-v_m_s, 0.0, 0.0};
  a = e.add_grain(g);
  g.position_m.x += 0.99 * kD;  // overlapping: a contact to bond
  g.velocity_m_s = {v_m_s, 0.0, 0.0};
  b = e.add_grain(g);
  return e;
}

TEST(BondTally, CountsBothGrainsOfABrokenBondAndClearsTheRecords) {
  // Two touching grains, bonded, pulled apart: the bond breaks.
  std::uint64_t a = 0, b = 0;
  Engine e = bonded_pair(1e-12, 0.05, a, b);
  ASSERT_EQ(e.form_bonds(), 1u);
  BondTally tally;
  for (int k = 0; k < 200 && tally.count(a) == 0; ++k) {
    e.step();
    tally.after_step(e, {k, e.time_s(), e.dt_s()});
    EXPECT_TRUE(e.broken_bonds().empty());
  }
  EXPECT_EQ(tally.count(a), 1);
  EXPECT_EQ(tally.count(b), 1);
  tally.forget(a);
  EXPECT_EQ(tally.count(a), 0);
  EXPECT_EQ(tally.count(b), 1);
}

TEST(BondTally, RemovingABondedGrainIsNoBrokenBond) {
  std::uint64_t a = 0, b = 0;
  Engine e = bonded_pair(1.0, 0.0, a, b);  // at rest, far below F_phi
  ASSERT_EQ(e.form_bonds(), 1u);
  e.step();
  e.remove_grain(b);
  // The engine records the bond's end, with the mode that says why.
  ASSERT_EQ(e.broken_bonds().size(), 1u);
  EXPECT_EQ(e.broken_bonds()[0].mode, BondBreak::removal);
  BondTally tally;
  tally.after_step(e, {0, e.time_s(), e.dt_s()});
  EXPECT_EQ(tally.count(a), 0);
  EXPECT_EQ(tally.count(b), 0);
  EXPECT_TRUE(e.broken_bonds().empty());
}

// A column of touching grains, bonded (or not), all deep below a bed height far above them.
Engine deep_column(bool bonded, int n) {
  EngineConfig c;
  c.box.lo = {0.0, 0.0, 0.0};
  c.box.hi = {0.004, 0.004, 0.01};
  c.effects.gravity = false;
  c.effects.bonds = bonded;
  c.bond_strength_N = 1.0;
  Engine e(c);
  for (int k = 0; k < n; ++k) {
    GrainInit g;
    g.radius_m = 0.5 * kD;
    g.position_m = {0.002, 0.002, 0.001 + 0.99 * kD * k};
    e.add_grain(g);
  }
  if (bonded) e.form_bonds();
  return e;
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> bonded_pairs(const Engine& e) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> v;
  for (const ContactInfo& c : e.contacts())
    if (c.bonded) v.emplace_back(std::min(c.id_a, c.id_b), std::max(c.id_a, c.id_b));
  std::sort(v.begin(), v.end());
  return v;
}

TEST(DeepGrains, ABondedBedIsFrozenButNeverParkedAndKeepsEveryBond) {
  const int n = 8;
  const BedHeight hb(0.009, 0.4, 0.004 * 0.004);  // every grain more than 3 d + 2 d deep
  Engine unbonded = deep_column(false, n);
  DeepGrains parking(3 * kD, 2 * kD, 1, hb, /*park=*/true);
  parking.settle(unbonded);
  EXPECT_EQ(unbonded.size(), 0u);  // the unbonded column leaves the engine
  EXPECT_EQ(parking.parked(), n);

  Engine bonded = deep_column(true, n);
  for (int k = 0; k < 5; ++k) bonded.step();  // histories of the bonded pairs
  const auto bonds0 = bonded_pairs(bonded);
  ASSERT_EQ(bonds0.size(), static_cast<std::size_t>(n - 1));
  DeepGrains frozen(3 * kD, 2 * kD, 1, hb, /*park=*/false);
  frozen.settle(bonded);
  for (int k = 0; k < 5; ++k) {
    bonded.step();
    frozen.after_step(bonded, {k, bonded.time_s(), bonded.dt_s()});
  }
  EXPECT_EQ(bonded.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(frozen.parked(), 0);
  EXPECT_EQ(bonded_pairs(bonded), bonds0);
  EXPECT_TRUE(bonded.broken_bonds().empty());
  for (std::size_t i = 0; i < bonded.size(); ++i) EXPECT_TRUE(bonded.particles().frozen[i]);
}

TEST(RestDetector, EndsAfterTheHoldWhenNothingSpeedsUpAndNotBefore) {
  Engine e = free_grains({{1e-6, 0.0, 0.0}});
  WindRun run;
  StepMotion motion(run);
  const double hold = 100.0 * e.dt_s();
  RestDetector rest(1e-5, hold, 0.0, motion, run);
  int steps = 0;
  for (int k = 0; k < 1000; ++k) {
    e.step();
    const WindStep s{k, e.time_s(), e.dt_s()};
    motion.after_step(e, s);
    ++steps;
    if (rest.after_step(e, s)) break;
  }
  EXPECT_TRUE(run.ended_at_rest);
  EXPECT_NEAR(run.at_rest_from_s, e.dt_s(), 1e-9 * e.dt_s());  // rest from the first step
  EXPECT_NEAR(steps, 101, 1);
  EXPECT_EQ(run.cost.steps, steps);
}

TEST(RestDetector, AGrainFasterThanTheRestSpeedKeepsTheRunGoing) {
  Engine e = free_grains({{1e-4, 0.0, 0.0}});
  WindRun run;
  StepMotion motion(run);
  RestDetector rest(1e-5, 10.0 * e.dt_s(), 0.0, motion, run);
  for (int k = 0; k < 100; ++k) {
    e.step();
    const WindStep s{k, e.time_s(), e.dt_s()};
    motion.after_step(e, s);
    ASSERT_FALSE(rest.after_step(e, s));
  }
  EXPECT_FALSE(run.ended_at_rest);
}

TEST(AdaptiveStep, HalvesForAFastGrainAndComesBackWhenItSlows) {
  std::vector<std::uint64_t> id;
  Engine e = free_grains({{0.0, 0.0, 0.0}}, &id);
  TimeStepRule rule;
  e.set_time_step(rule);
  WindRun run;
  const double dt0 = e.dt_s();
  run.dt_min_s = dt0;
  StepMotion motion(run);
  const double skin = 0.1 * kD;  // the engine's default
  AdaptiveStep step(rule, skin, e, motion, run);
  // 0.8 skin in a base step: more than half the skin, so the step is halved once (0.4 skin).
  e.set_velocity(id[0], {0.8 * skin / dt0, 0.0, 0.0});
  e.step();
  motion.after_step(e, {0, e.time_s(), dt0});
  step.after_step(e, {0, e.time_s(), dt0});
  EXPECT_EQ(run.dt_changes, 1);
  EXPECT_DOUBLE_EQ(step.dt_s(), dt0 / 2.0);
  EXPECT_DOUBLE_EQ(run.dt_min_s, dt0 / 2.0);
  EXPECT_DOUBLE_EQ(step.next_dt_s(e), dt0 / 2.0);
  // At rest: back to the contact rule's step.
  e.set_velocity(id[0], {0.0, 0.0, 0.0});
  e.step();
  motion.after_step(e, {1, e.time_s(), dt0 / 2.0});
  step.after_step(e, {1, e.time_s(), dt0 / 2.0});
  EXPECT_EQ(run.dt_changes, 2);
  EXPECT_DOUBLE_EQ(step.next_dt_s(e), dt0);
}

// A grain thrown by hand off a frozen grain resting on the floor, under gravity, without drag:
// the launch record is its state in the first step free of contact, and from there the flight
// is ballistic, so the criterion's record follows from it: v = v0 + g t, x = x0 + v0 t + g t^2 / 2
// (velocity Verlet is exact for a constant force).
TEST(LaunchTracker, AGrainThrownFromContactRecordsTheStateItLeftContactIn) {
  EngineConfig c;
  c.box.lo = {0.0, 0.0, 0.0};
  c.box.hi = {20 * kD, 20 * kD, 200 * kD};
  Engine e(c);
  GrainInit g;
  g.radius_m = 0.5 * kD;
  g.position_m = {10 * kD, 10 * kD, 0.5 * kD};
  g.frozen = true;
  e.add_grain(g);
  g.frozen = false;
  g.position_m.z += 0.99 * kD;  // pressed onto the one below: it touches for a few steps
  const Vec3 v0{0.3, 0.05, 0.5};
  g.velocity_m_s = v0;
  const std::uint64_t id = e.add_grain(g);
  const double area = 400 * kD * kD;
  BedHeight hb(1.5 * kD, 0.4, area);  // the thrown grain's centre starts at H_bed
  AeroDrag drag(fluid::WindProfile::log_law(0.0, kD / 30.0), fluid::Air{}, fluid::AeroOptions{},
                2650.0, 20 * kD, 20 * kD);  // not added to the engine: no drag
  auto path = std::make_shared<PathLengths>();
  e.add_observer(path);
  BondTally bonds;
  LaunchTracker launch(kD, hb);
  WindRun run;
  TakeoffDetector takeoff(kD, M_PI / 6 * kD * kD * kD, hb, drag, {*path, bonds, nullptr, launch},
                          run);
  std::vector<std::uint32_t> counts;
  int touching_steps = 0;
  for (std::int64_t k = 0; k < 20000 && run.events.empty(); ++k) {
    e.step();
    e.contact_counts(counts);
    if (e.contains(id)) touching_steps += counts[e.index_of(id)] > 0;
    const WindStep st{k, e.time_s(), e.dt_s()};
    launch.after_step(e, st);
    takeoff.after_step(e, st);
  }
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_GE(touching_steps, 1);  // it started in contact
  const TakeoffEvent& ev = run.events[0];
  const GrainState& lc = ev.last_contact;
  EXPECT_NEAR(lc.time_s, (touching_steps + 1) * e.dt_s(), 1e-9 * e.dt_s());
  EXPECT_LT(lc.time_s, ev.time_s);
  EXPECT_LT(lc.position_m.z, ev.position_m.z);
  EXPECT_LT(lc.height_above_bed_d, 0.01);
  const double gz = c.gravity_m_s2.z;
  EXPECT_NEAR(ev.position_m.z - ev.h_bed_m, kD, 0.1 * kD);
  // The contact (spring and dashpot) acted on it for those steps: near, not at, v0.
  EXPECT_NEAR(lc.velocity_m_s.z, v0.z, 0.2 * v0.z);
  EXPECT_NE(lc.velocity_m_s.z, v0.z + gz * lc.time_s);
  const double t = ev.time_s - lc.time_s;
  const Vec3 u = lc.velocity_m_s;
  EXPECT_NEAR(ev.velocity_m_s.x, u.x, 1e-12);
  EXPECT_NEAR(ev.velocity_m_s.y, u.y, 1e-12);
  EXPECT_NEAR(ev.velocity_m_s.z, u.z + gz * t, 1e-9 * v0.z);
  EXPECT_NEAR(ev.position_m.x, lc.position_m.x + u.x * t, 1e-9 * kD);
  EXPECT_NEAR(ev.position_m.z, lc.position_m.z + u.z * t + 0.5 * gz * t * t, 1e-9 * kD);
  // The two launch angles differ as the ballistic arc says: alpha falls as w falls.
  EXPECT_LT(ev.alpha_deg, takeoff_alpha_deg(u));
}

// The engine's per-grain contact count: grains and walls, and nothing once apart.
TEST(LaunchTracker, ContactCountsSeeGrainAndWallPartners) {
  EngineConfig c;
  c.box.lo = {0.0, 0.0, 0.0};
  c.box.hi = {20 * kD, 20 * kD, 20 * kD};
  c.effects.gravity = false;
  Engine e(c);
  GrainInit g;
  g.radius_m = 0.5 * kD;
  g.position_m = {10 * kD, 10 * kD, 0.499 * kD};  // on the floor
  const std::uint64_t a = e.add_grain(g);
  g.position_m.z += 0.999 * kD;
  const std::uint64_t b = e.add_grain(g);
  g.position_m = {3 * kD, 3 * kD, 10 * kD};
  const std::uint64_t f = e.add_grain(g);
  e.step();
  std::vector<std::uint32_t> n;
  e.contact_counts(n);
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[e.index_of(a)], 2u);  // floor and b
  EXPECT_EQ(n[e.index_of(b)], 1u);
  EXPECT_EQ(n[e.index_of(f)], 0u);
}

TEST(Steadiness, GammaQMatchesClosedForms) {
  for (double x : {0.1, 0.7, 1.5, 4.0, 12.0}) {
    EXPECT_NEAR(regularized_gamma_q(1.0, x), std::exp(-x), 1e-12) << x;
    EXPECT_NEAR(regularized_gamma_q(0.5, x), std::erfc(std::sqrt(x)), 1e-12) << x;
  }
  EXPECT_EQ(regularized_gamma_q(2.0, 0.0), 1.0);
}

std::vector<TakeoffEvent> events_at(const std::vector<double>& times) {
  std::vector<TakeoffEvent> ev;
  for (double t : times) {
    TakeoffEvent e;
    e.time_s = t;
    ev.push_back(e);
  }
  return ev;
}

TEST(Steadiness, EvenTakeoffsAreSteadyABurstIsNot) {
  std::vector<double> even, burst;
  for (int i = 0; i < 50; ++i) {
    even.push_back(0.1 + 0.9 * (i + 0.5) / 50.0);
    burst.push_back(0.1 + 0.1 * (i + 0.5) / 50.0);
  }
  const Steadiness a = steadiness_of(events_at(even), 0.1, 1.0, 5);
  EXPECT_EQ(a.count, 50);
  EXPECT_EQ(a.block_counts, (std::vector<std::int64_t>{10, 10, 10, 10, 10}));
  EXPECT_NEAR(a.p_value, 1.0, 1e-12);
  EXPECT_TRUE(a.steady);
  const Steadiness b = steadiness_of(events_at(burst), 0.1, 1.0, 5);
  EXPECT_EQ(b.block_counts[0], 50);
  EXPECT_LT(b.p_value, 1e-6);
  EXPECT_FALSE(b.steady);
  // Outside the window: not counted.
  const Steadiness c = steadiness_of(events_at({0.05, 1.5}), 0.1, 1.0, 5);
  EXPECT_EQ(c.count, 0);
  EXPECT_EQ(c.p_value, 0.0);
  EXPECT_FALSE(c.steady);
}

}  // namespace
