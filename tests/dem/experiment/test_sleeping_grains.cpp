// Sleeping grains in the experiment (CaseSpec::sleep): a bed at rest falls entirely asleep; the
// drag acts on sleeping surface grains and a rising wind wakes them; a threshold search finds
// the same bracket as without sleep; the knobs are range-checked by name.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "dem/core/error.hpp"
#include "dem/core/grain_sleep.hpp"
#include "dem/experiment/aero_drag.hpp"
#include "dem/experiment/entrainment_case.hpp"
#include "dem/experiment/sleeping_grains.hpp"
#include "small_bed.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;

namespace {

using test_beds::coarse_search;
using test_beds::small_bed;
using test_beds::small_case;
using test_beds::small_threshold_case;

double t_ref(const CaseSpec& s) { return std::sqrt(s.diameter_m / 9.81); }

}  // namespace

TEST(SleepingGrains, ABedAtRestUnderNoWindFallsEntirelyAsleep) {
  CaseSpec s = small_case();
  s.sleep.enabled = true;
  WindRunOptions o;
  o.duration_s = 4.0 * t_ref(s);
  const WindRun w = run_wind(s, small_bed(), 0.0, o);
  EXPECT_EQ(w.sleeping_end, w.grains_start);
  EXPECT_EQ(w.frozen_end, w.grains_start);
  EXPECT_EQ(w.sleep_wakes, 0);
  EXPECT_TRUE(w.events.empty());
  // Asleep after the hold (half a t_ref), so it integrated less than a quarter of the steps.
  s.sleep.enabled = false;
  const WindRun full = run_wind(s, small_bed(), 0.0, o);
  EXPECT_EQ(full.sleeping_end, 0);
  EXPECT_LT(w.cost.particle_steps, 0.25 * full.cost.particle_steps);
}

// The calm bed's surface grains fall asleep under a light wind; raising the wind wakes them
// (the drag acts on sleepers and their imbalance is the drag's rise), and only them.
TEST(SleepingGrains, ARisingDragWakesTheSleepingSurfaceGrains) {
  const CaseSpec s = small_case();
  Engine e = Engine::load_state(small_bed().state_path);
  Effects eff = e.config().effects;
  eff.external_forces = true;
  e.set_effects(eff);
  const double lx = s.box_x_d * s.diameter_m, ly = s.box_y_d * s.diameter_m;
  const double h_bed = small_bed().stats.h_bed_m + e.config().box.lo.z;
  auto wind = [&](double u) { return fluid::WindProfile::log_law(u, s.z0_d * s.diameter_m, s.kappa); };
  auto drag = std::make_shared<AeroDrag>(wind(0.05), s.air, s.aero, s.material.density_kg_m3, lx, ly);
  drag->set_h_bed(h_bed);
  drag->set_drag_frozen(true);
  e.add_external_force(drag);
  GrainSleep sleep(sleep_rule(SleepSettings{}, s.diameter_m, 9.81), e);
  auto run_for = [&](double t) {
    const double end = e.time_s() + t;
    while (e.time_s() < end) {
      e.step();
      sleep.update(e, e.time_s());
    }
  };
  // The wind's start sets the bed creeping: grains that fell asleep early wake as their
  // neighbours creep on, and the whole bed is asleep once the creep has died out.
  run_for(6.0 * t_ref(s));
  ASSERT_EQ(sleep.sleeping(), static_cast<std::int64_t>(e.size()));
  // Asleep, the exposed grains still feel the light wind's drag.
  EXPECT_GT(drag->exposed_last(), 0u);
  const std::int64_t wakes0 = sleep.wakes();
  run_for(0.5 * t_ref(s));
  EXPECT_EQ(sleep.wakes(), wakes0);  // an unchanged drag wakes nobody
  drag->set_wind(wind(0.3));
  e.step();
  sleep.update(e, e.time_s());
  EXPECT_GT(sleep.wakes(), wakes0);
  const ParticleStore& p = e.particles();
  std::size_t woken = 0, deep_woken = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i]) continue;
    ++woken;
    deep_woken += p.z[i] + p.radius[i] < h_bed - s.diameter_m;
  }
  EXPECT_EQ(woken, static_cast<std::size_t>(sleep.wakes() - wakes0));
  EXPECT_EQ(deep_woken, 0u);  // the first step's wakes are the exposed grains, no deeper
}

TEST(SleepingGrains, TheThresholdBracketIsTheSameAsWithoutSleep) {
  CaseSpec s = small_threshold_case();
  ThresholdSearch q = coarse_search();
  const ThresholdResult off = find_threshold(s, small_bed(), q);
  s.sleep.enabled = true;
  const ThresholdResult on = find_threshold(s, small_bed(), q);
  EXPECT_DOUBLE_EQ(on.lower_m_s, off.lower_m_s);
  EXPECT_DOUBLE_EQ(on.upper_m_s, off.upper_m_s);
  EXPECT_LT(on.cost.particle_steps, off.cost.particle_steps);
}

TEST(SleepingGrains, KnobsAreRangeCheckedByName) {
  CaseSpec s = small_case();
  s.sleep.enabled = true;
  EXPECT_NO_THROW(validate_case_spec(s));
  s.sleep.wake_force_G = s.sleep.force_G;  // no hysteresis
  try {
    validate_case_spec(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("case.sleep.wake_force_G"), std::string::npos) << e.what();
  }
  s = small_case();
  s.sleep.enabled = true;
  s.sleep.speed_v_ref = 0.1;
  try {
    validate_case_spec(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("case.sleep.speed_v_ref"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 0.01]"), std::string::npos) << e.what();
  }
  s.sleep.enabled = false;  // off: the knobs are not read
  EXPECT_NO_THROW(validate_case_spec(s));
}
