// Sleeping grains (dem/core/grain_sleep.hpp): a layer at rest falls asleep; a sleeper wakes when
// a falling grain hits it and when a force on it rises past the wake tolerance, and not before.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "dem/core/grain_sleep.hpp"
#include "helpers.hpp"

namespace entrain::dem {
namespace {

using namespace testing;

constexpr double kG = common::kGravity_m_s2;

/// A square layer of 4 x 4 grains on the floor of a periodic 4 d x 4 d box.
Engine floor_layer() {
  EngineConfig c;
  c.box.lo = {0, 0, 0};
  c.box.hi = {4 * kD, 4 * kD, 20 * kD};
  c.box.z_lo = Boundary::wall;
  c.box.z_hi = Boundary::reflect;
  Engine e(c);
  for (int ix = 0; ix < 4; ++ix)
    for (int iy = 0; iy < 4; ++iy) {
      GrainInit g;
      g.radius_m = kR;
      g.position_m = {(ix + 0.5) * kD, (iy + 0.5) * kD, kR};
      e.add_grain(g);
    }
  return e;
}

SleepRule rule() {
  SleepRule r;
  r.speed_m_s = 1e-4 * std::sqrt(kG * kD);
  r.sleep_accel_m_s2 = 0.01 * kG;
  r.wake_accel_m_s2 = 0.03 * kG;
  r.hold_s = 0.5 * std::sqrt(kD / kG);
  r.batch_steps = 16;
  return r;
}

/// Steps with the sleep rule until t_s has passed.
void run_for(Engine& e, GrainSleep& s, double t_s) {
  const double t_end = e.time_s() + t_s;
  while (e.time_s() < t_end) {
    e.step();
    s.update(e, e.time_s());
  }
}

TEST(GrainSleep, ALayerAtRestFallsAsleepAndStaysAsleep) {
  Engine e = floor_layer();
  GrainSleep s(rule(), e);
  EXPECT_TRUE(e.skip_resting_pairs());
  run_for(e, s, 3.0 * std::sqrt(kD / kG));
  EXPECT_EQ(s.sleeping(), 16);
  EXPECT_EQ(s.wakes(), 0);
  // Asleep on the floor, its imbalance stays below the sleep tolerance: no grain wakes.
  run_for(e, s, 2.0 * std::sqrt(kD / kG));
  EXPECT_EQ(s.sleeping(), 16);
  EXPECT_EQ(s.wakes(), 0);
  s.release(e);
  EXPECT_FALSE(e.skip_resting_pairs());
  for (std::uint8_t f : e.particles().frozen) EXPECT_EQ(f, 0);
}

TEST(GrainSleep, ASleeperWakesWhenAFallingGrainHitsIt) {
  Engine e = floor_layer();
  GrainSleep s(rule(), e);
  run_for(e, s, 3.0 * std::sqrt(kD / kG));
  ASSERT_EQ(s.sleeping(), 16);
  // Dropped from 3 d onto the middle of grain 6 (at x = 1.5 d, y = 1.5 d).
  const std::uint64_t target = 6;  // ids count from 1 along y, then x
  GrainInit g;
  g.radius_m = kR;
  g.position_m = {1.5 * kD, 1.5 * kD, 4 * kD};
  const std::uint64_t falling = e.add_grain(g);
  bool target_woke = false;
  const double t_end = e.time_s() + 3.0 * std::sqrt(kD / kG);
  while (e.time_s() < t_end && !target_woke) {
    e.step();
    s.update(e, e.time_s());
    target_woke = !s.asleep(target);
  }
  EXPECT_TRUE(target_woke);
  // It woke when hit: the falling grain had come down to touching height.
  const std::size_t k = e.index_of(falling);
  EXPECT_LT(e.particles().z[k], 2.05 * kD);
  EXPECT_GT(s.wakes(), 0);
}

TEST(GrainSleep, ASleeperWakesWhenTheForceOnItRisesPastTheWakeTolerance) {
  Engine e = floor_layer();
  const std::uint64_t id = e.particles().id[0];
  const double m = e.particles().mass[0];
  GrainSleep s(rule(), e);
  run_for(e, s, 3.0 * std::sqrt(kD / kG));
  ASSERT_TRUE(s.asleep(id));
  // A horizontal push rising from 0 at 0.05 m g per sqrt(d / g) (a drag that grows).
  const double t0 = e.time_s();
  const double rate = m * kG / (20.0 * std::sqrt(kD / kG));
  e.add_external_force(std::make_shared<PushForce>(id, Vec3{-rate * t0, 0, 0}, Vec3{rate, 0, 0}));
  double woke_at = -1.0;
  while (e.time_s() < t0 + std::sqrt(kD / kG) && woke_at < 0.0) {
    e.step();
    s.update(e, e.time_s());
    if (!s.asleep(id)) woke_at = e.time_s();
  }
  ASSERT_GT(woke_at, 0.0);
  // The push at waking: above 0.03 m g, and within a step's rise of it.
  const double f = rate * (woke_at - t0);
  EXPECT_GT(f, 0.03 * m * kG);
  EXPECT_LT(f, 0.03 * m * kG + 2.0 * rate * e.dt_s());
  // The others stay asleep: nothing on them changed.
  EXPECT_EQ(s.sleeping(), 15);
}

}  // namespace
}  // namespace entrain::dem
