// Entrainment runs on a small bed (491 grains over 8d x 8d, shared cache with test_bed.cpp):
// calm below threshold, steady loss far above, one take-off record per removed grain, Eq. 11,
// frozen deep grains, threshold bracketing, trajectories, rate runs stopped at a target count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "common/constants.hpp"
#include "dem/core/error.hpp"
#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/case_json.hpp"
#include "dem/experiment/entrainment_case.hpp"
#include "dem/experiment/takeoff_launch.hpp"
#include "small_bed.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;

namespace {

using test_beds::coarse_search;
using test_beds::small_bed;
using test_beds::small_case;
using test_beds::small_threshold_case;

// Far above the threshold of this bed (about 0.6 m/s, see docs/physics.md (part 2)).
constexpr double kStrongWind = 1.6;

}  // namespace

TEST(Entrainment, BedHeightFollowsEq11) {
  BedHeight h(2e-3, 0.4, 1e-5);
  const double v = 4.0e-12;
  h.remove_volume(v);
  EXPECT_NEAR(h.value_m(), 2e-3 - v / (0.6 * 1e-5), 1e-18);
  EXPECT_NEAR(h.eq11_absolute_m(6e-9), 1e-3, 1e-15);
  EXPECT_THROW(BedHeight(1e-3, 1.0, 1e-5), ConfigError);
}

TEST(Entrainment, CalmBedBelowThresholdLosesNoGrain) {
  const CaseSpec s = small_case();
  WindRunOptions o;
  o.duration_s = 0.04;  // 4x the response time seen far above threshold
  const WindRun w = run_wind(s, small_bed(), 0.2, o);
  EXPECT_TRUE(w.events.empty());
  EXPECT_EQ(w.grains_end, w.grains_start);
  EXPECT_DOUBLE_EQ(w.h_bed_end_m, w.h_bed_start_m);
  EXPECT_NEAR(w.duration_s, 0.04, 2e-6);
}

// A bed that comes to rest under the steady wind ends its run there (WindRunOptions::
// stop_at_rest): the same outcome as the whole run (no take-off, no grain lost), in fewer steps.
// A bed that keeps moving never ends at rest.
TEST(Entrainment, ARunWhoseBedComesToRestEndsThereWithTheSameOutcome) {
  const CaseSpec s = small_case();
  WindRunOptions o;
  o.duration_s = 0.05;
  const WindRun full = run_wind(s, small_bed(), 0.2, o);
  o.stop_at_rest = true;
  const WindRun rest = run_wind(s, small_bed(), 0.2, o);
  EXPECT_TRUE(full.events.empty());
  EXPECT_FALSE(full.ended_at_rest);
  ASSERT_TRUE(rest.ended_at_rest);
  EXPECT_TRUE(rest.events.empty());
  EXPECT_EQ(rest.grains_end, full.grains_end);
  EXPECT_DOUBLE_EQ(rest.h_bed_end_m, full.h_bed_end_m);
  // It rested for the hold, one sqrt(d / g), before it ended, and ended early.
  const double hold = std::sqrt(s.diameter_m / 9.8);
  EXPECT_GT(rest.at_rest_from_s, 0.0);
  EXPECT_GE(rest.duration_s - rest.at_rest_from_s, hold - 2.0 * rest.dt_s);
  EXPECT_LT(rest.duration_s, 0.8 * full.duration_s);
  EXPECT_LT(rest.cost.steps, full.cost.steps);
  // Far above the threshold the bed never rests.
  o.duration_s = 0.005;
  const WindRun strong = run_wind(s, small_bed(), kStrongWind, o);
  EXPECT_FALSE(strong.ended_at_rest);
  EXPECT_NEAR(strong.duration_s, 0.005, 2e-6);
  // Bad options name the field and the range.
  o.rest_speed_v_ref = 0.0;
  try {
    run_wind(s, small_bed(), 0.2, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rest_speed_v_ref"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 0.01]"), std::string::npos) << e.what();
  }
  o.rest_speed_v_ref = 1e-4;
  o.rest_hold_t_ref = 0.01;
  EXPECT_THROW(run_wind(s, small_bed(), 0.2, o), ConfigError);
}

// Strong winds cap the time step so that a grain driven at the wind speed of its top (1.5 d
// above H_bed) moves at most half the neighbour skin (0.1 d) per step; moderate winds keep the
// preset's fraction of the contact time.
TEST(Entrainment, TheTimeStepFollowsTheFastestGrainNotTheWind) {
  const CaseSpec s = small_case();
  const double m = M_PI / 6.0 * s.material.density_kg_m3 * std::pow(s.diameter_m, 3);
  const double kn = M_PI * s.diameter_m * s.material.youngs_modulus_Pa / 4.0;
  const double tc = M_PI * std::sqrt(0.5 * m / kn);
  const double skin = 0.1 * s.diameter_m;
  WindRunOptions o;
  o.duration_s = 2e-5;
  // A wind far beyond any bed's strength starts on a bed at rest: the step stays the contact
  // step (the wind speed itself, ~65 m/s at 1.5 d, would allow only skin / 2 / 65 m/s).
  const WindRun start = run_wind(s, small_bed(), 8.0, o);
  EXPECT_NEAR(start.dt_s, s.dt_fraction * tc, 1e-3 * s.dt_fraction * tc);
  EXPECT_EQ(start.dt_min_s, start.dt_s);
  EXPECT_EQ(start.dt_changes, 0);
  // Kept blowing, it strips the bed and throws grains fast: the step shrinks with the fastest
  // grain, every move stays within the skin (half of it up to one step's acceleration), and
  // the run completes.
  o.duration_s = 0.01;
  const WindRun strong = run_wind(s, small_bed(), 40.0, o);
  double vmax = 0.0;
  for (const TakeoffEvent& ev : strong.events) vmax = std::max(vmax, ev.speed_m_s);
  std::printf("u* = 40 m/s: %zu take-offs, fastest %.3g m/s, dt %.3g .. %.3g s, %lld changes, max move %.3g skin\n",
              strong.events.size(), vmax, strong.dt_min_s, strong.dt_s,
              static_cast<long long>(strong.dt_changes), strong.max_step_displacement_m / skin);
  EXPECT_GT(strong.events.size(), 0u);
  EXPECT_LT(strong.dt_min_s, strong.dt_s);
  EXPECT_GT(strong.dt_changes, 0);
  EXPECT_LE(strong.max_step_displacement_m, 0.6 * skin);
  EXPECT_NEAR(strong.duration_s, o.duration_s, strong.dt_s);
}

TEST(Entrainment, FarAboveThresholdGrainsLeaveAndEveryOneIsRecordedOnce) {
  CaseSpec s = small_case();
  s.rate_duration_s = 0.04;
  s.rate_transient_s = 0.005;
  s.trajectory_sample = 3;
  s.trajectory_every_steps = 50;
  s.trajectory_dir = (std::filesystem::temp_directory_path() /
                      ("entrain-exp-traj-" + std::to_string(::getpid()))).string();
  const RateResult r = measure_rate(s, small_bed(), kStrongWind);
  const WindRun& w = r.run;
  ASSERT_GE(w.events.size(), 20u);
  // Counts add up: every removed grain has exactly one record.
  EXPECT_EQ(w.grains_start - w.grains_end, static_cast<std::int64_t>(w.events.size()));
  std::set<std::uint64_t> ids;
  for (const TakeoffEvent& e : w.events) ids.insert(e.grain_id);
  EXPECT_EQ(ids.size(), w.events.size());
  // Each record is a take-off: centre one d above the bed, moving up, consistent angles.
  const double d = s.diameter_m;
  double last_t = 0.0;
  for (const TakeoffEvent& e : w.events) {
    EXPECT_GT(e.position_m.z, e.h_bed_m + d);
    EXPECT_LT(e.position_m.z, e.h_bed_m + d + 0.1 * d);  // caught within the step it crossed
    EXPECT_GT(e.velocity_m_s.z, 0.0);
    EXPECT_NEAR(e.speed_m_s, norm(e.velocity_m_s), 1e-12);
    EXPECT_NEAR(std::tan(e.alpha_deg * M_PI / 180.0) * e.velocity_m_s.x, e.velocity_m_s.z,
                1e-9 * e.speed_m_s + 1e-12);
    EXPECT_GT(e.alpha_deg, 0.0);
    EXPECT_LT(e.alpha_deg, 180.0);
    EXPECT_GT(e.path_length_m, 0.0);
    EXPECT_GE(e.time_s, last_t);
    last_t = e.time_s;
    // The launch at last contact: before the criterion, lower, at or above the band's floor.
    const GrainState& lc = e.last_contact;
    EXPECT_LE(lc.time_s, e.time_s);
    EXPECT_LE(lc.position_m.z, e.position_m.z);
    EXPECT_GT(lc.position_m.z, lc.h_bed_m - kLaunchBandBelow_d * d);
    EXPECT_NEAR(lc.height_above_bed_d, (lc.position_m.z - lc.h_bed_m) / d, 1e-12);
    EXPECT_GE(lc.h_bed_m, e.h_bed_m);  // the bed only comes down
  }
  // Most grains leave their last contact well below the criterion height.
  int below = 0;
  for (const TakeoffEvent& e : w.events) below += e.last_contact.height_above_bed_d < 0.9;
  EXPECT_GT(below, static_cast<int>(w.events.size()) / 2);
  // Eq. 11: each take-off lowers H_bed by V / ((1 - p) A).
  const double lower = static_cast<double>(w.events.size()) * M_PI / 6.0 * d * d * d /
                       ((1.0 - small_bed().stats.porosity) * 64.0 * d * d);
  EXPECT_NEAR(w.h_bed_start_m - w.h_bed_end_m, lower, 1e-12);
  // The rate over the steady window, its Poisson uncertainty and the block counts.
  EXPECT_GT(r.count_in_window, 10);
  const double area = 64.0 * d * d, T = r.window_end_s - r.window_start_s;
  EXPECT_NEAR(r.rate_per_m2_s, r.count_in_window / (area * T), 1e-9 * r.rate_per_m2_s);
  EXPECT_NEAR(r.rate_uncertainty_per_m2_s, std::sqrt(double(r.count_in_window)) / (area * T),
              1e-9 * r.rate_per_m2_s);
  std::int64_t sum = 0;
  for (auto c : r.block_counts) sum += c;
  EXPECT_EQ(sum, r.count_in_window);
  EXPECT_TRUE(r.steady) << "p = " << r.steadiness_p_value;
  EXPECT_NEAR(r.window_start_s, r.t_crit_s + 0.005, 1e-12);
  // Trajectories from rest to take-off, CSV and VTK.
  ASSERT_FALSE(w.trajectories.empty());
  for (const Trajectory& t : w.trajectories) {
    ASSERT_GE(t.points.size(), 2u);
    EXPECT_LT(t.points.front().speed_m_s, 0.05 * std::sqrt(9.8 * d));
    EXPECT_GT(t.points.back().z_m, t.points.front().z_m);
  }
  char tag[64];
  std::snprintf(tag, sizeof tag, "/trajectories-u%.4f", kStrongWind);
  std::ifstream csv(s.trajectory_dir + tag + ".csv"), vtk(s.trajectory_dir + tag + ".vtk");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "grain_id,t_s,x_m,y_m,z_m,speed_m_s");
  std::size_t rows = 0, pts = 0;
  while (std::getline(csv, line)) ++rows;
  for (const Trajectory& t : w.trajectories) pts += t.points.size();
  EXPECT_EQ(rows, pts);
  ASSERT_TRUE(std::getline(vtk, line));
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::filesystem::remove_all(s.trajectory_dir);
}

// A bed that erodes (docs/physics.md (part 2)): the rate run ends once the surface has come
// down rate_max_erosion_d, and everything before that end is the same run as without it.
TEST(Entrainment, ARateRunEndsOnceTheBedHasComeDownByTheErosionLimit) {
  CaseSpec s = small_case();
  s.rate_duration_s = 0.04;
  s.rate_transient_s = 0.005;
  s.rate_max_erosion_d = 0.25;  // about 19 grains of this bed
  const double d = s.diameter_m;
  const RateResult r = measure_rate(s, small_bed(), kStrongWind);
  const WindRun& w = r.run;
  ASSERT_TRUE(w.ended_eroded);
  EXPECT_LT(w.duration_s, s.rate_duration_s - 100.0 * w.dt_s);
  // It ended in the step whose take-offs brought H_bed down by the limit, not later.
  const double per_grain =
      M_PI / 6.0 * d * d * d / ((1.0 - small_bed().stats.porosity) * 64.0 * d * d);
  const double drop = w.h_bed_start_m - w.h_bed_end_m;
  std::size_t last_step = 0;
  for (const TakeoffEvent& e : w.events) last_step += e.time_s == w.events.back().time_s;
  EXPECT_GE(drop, 0.25 * d * (1.0 - 1e-12));
  EXPECT_LT(drop - static_cast<double>(last_step) * per_grain, 0.25 * d);
  EXPECT_NEAR(w.events.back().time_s, w.duration_s, 1e-12);
  // The window: from no later than the take-off that made half the erosion to the end.
  EXPECT_DOUBLE_EQ(r.window_end_s, w.duration_s);
  EXPECT_LE(r.window_start_s, w.events[(w.events.size() - 1) / 2].time_s);
  EXPECT_LE(r.window_start_s, r.t_crit_s + s.rate_transient_s);
  const double area = 64.0 * d * d, T = r.window_end_s - r.window_start_s;
  ASSERT_GT(T, 0.0);
  EXPECT_GE(r.count_in_window, static_cast<std::int64_t>(w.events.size() / 2));
  EXPECT_NEAR(r.rate_per_m2_s, r.count_in_window / (area * T), 1e-9 * r.rate_per_m2_s);
  // Without the limit the same run goes on: identical take-offs up to the end, then more.
  CaseSpec off = s;
  off.rate_max_erosion_d = 0.0;
  const RateResult full = measure_rate(off, small_bed(), kStrongWind);
  EXPECT_FALSE(full.run.ended_eroded);
  EXPECT_NEAR(full.run.duration_s, s.rate_duration_s, full.run.dt_s);
  ASSERT_GT(full.run.events.size(), w.events.size());
  for (std::size_t k = 0; k < w.events.size(); ++k) {
    EXPECT_EQ(full.run.events[k].grain_id, w.events[k].grain_id) << k;
    EXPECT_EQ(full.run.events[k].time_s, w.events[k].time_s) << k;
  }
  // Out of range: names the field and the range.
  CaseSpec bad = small_case();
  bad.rate_max_erosion_d = 0.1;
  try {
    validate_case_spec(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("case.rate_max_erosion_d"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0.25, 1000]"), std::string::npos) << e.what();
  }
  WindRunOptions o;
  o.max_erosion_m = -1.0;
  EXPECT_THROW(run_wind(small_case(), small_bed(), 0.2, o), ConfigError);
}

// A rate run stopped at a target count of take-offs (docs/physics.md (part 2), "Rate"): the
// estimator of a count-stopped window is unbiased on drawn Poisson processes, and on the small
// bed the run ends in the step of the window's N-th take-off with the rate of the run that goes
// on to its full duration, within its Poisson interval.
namespace {

// The message of the ConfigError validate_case_spec throws for s ("" if none).
std::string spec_error(const CaseSpec& s) {
  try {
    validate_case_spec(s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Poisson processes of rate lambda, each drawn to its N-th event at time T: the mean of
// (N - 1) / T is lambda, that of N / T is lambda N / (N - 1), and the spread of (N - 1) / T is
// the stated lambda / sqrt(N - 2).
TEST(RateTarget, CountStoppedEstimatorIsUnbiasedOnPoissonProcesses) {
  const double lambda_per_s = 2000.0, area_m2 = 1.0;
  std::mt19937_64 rng(20261217);
  std::exponential_distribution<double> gap(lambda_per_s);
  for (const std::int64_t n : {5, 10, 25}) {
    const int draws = 200000;
    double sum = 0.0, sum2 = 0.0, sum_naive = 0.0, sum_sigma = 0.0;
    for (int k = 0; k < draws; ++k) {
      double t = 0.0;
      for (std::int64_t i = 0; i < n; ++i) t += gap(rng);
      const CountStoppedRate q = count_stopped_rate(n, t, area_m2);
      sum += q.rate_per_m2_s;
      sum2 += q.rate_per_m2_s * q.rate_per_m2_s;
      sum_sigma += q.uncertainty_per_m2_s;
      sum_naive += static_cast<double>(n) / (area_m2 * t);
    }
    const double mean = sum / draws, sd = std::sqrt(sum2 / draws - mean * mean);
    const double se = sd / std::sqrt(static_cast<double>(draws));
    EXPECT_NEAR(mean, lambda_per_s, 4.0 * se) << "N = " << n;
    // The naive estimator's bias is resolved by the same draws: the test can tell them apart.
    const double naive_mean = sum_naive / draws;
    const double expected_naive = lambda_per_s * n / (n - 1.0);
    EXPECT_NEAR(naive_mean, expected_naive, 4.0 * se * n / (n - 1.0)) << "N = " << n;
    EXPECT_GT(naive_mean - lambda_per_s, 20.0 * se) << "N = " << n;
    EXPECT_NEAR(sd, lambda_per_s / std::sqrt(n - 2.0), 0.02 * sd) << "N = " << n;
    // The stated uncertainty is the spread, estimated from each draw: right on average within
    // the estimate's own scatter (E[1/sqrt] of the drawn rate, a few % for N >= 5).
    EXPECT_NEAR(sum_sigma / draws, sd, 0.05 * sd) << "N = " << n;
  }
}

TEST(RateTarget, ARunStopsAtTheNthSteadyTakeoffWithTheRateOfTheFullRun) {
  CaseSpec s = small_case();
  s.rate_duration_s = 0.04;
  s.rate_transient_s = 0.005;
  s.rate_max_erosion_d = 0.0;  // the count alone ends the run
  s.rate_blocks = 2;           // the least target is 5 per block: 10 take-offs, a short run
  CaseSpec full_spec = s;
  s.rate_target_takeoffs = 10;
  const RateResult r = measure_rate(s, small_bed(), kStrongWind);
  const RateResult full = measure_rate(full_spec, small_bed(), kStrongWind);
  const WindRun& w = r.run;
  ASSERT_TRUE(w.ended_at_target);
  EXPECT_FALSE(full.run.ended_at_target);
  EXPECT_LT(w.duration_s, s.rate_duration_s - 100.0 * w.dt_s);
  // The window starts after the transient, as without a target, and ends in the step of its
  // 10th take-off: fewer than 10 before that step, at least 10 with it.
  EXPECT_DOUBLE_EQ(r.window_start_s, r.t_crit_s + s.rate_transient_s);
  EXPECT_DOUBLE_EQ(r.window_end_s, w.duration_s);
  EXPECT_DOUBLE_EQ(w.events.back().time_s, w.duration_s);
  std::int64_t before_end = 0, in_window = 0;
  for (const TakeoffEvent& e : w.events) {
    if (e.time_s < r.window_start_s) continue;
    ++in_window;
    before_end += e.time_s < r.window_end_s;
  }
  EXPECT_LT(before_end, 10);
  EXPECT_GE(in_window, 10);
  EXPECT_EQ(r.count_in_window, in_window);
  // The estimator of a count-stopped window, and the blocks of the take-offs before its end.
  const double d = s.diameter_m, area = 64.0 * d * d, T = r.window_end_s - r.window_start_s;
  EXPECT_NEAR(r.rate_per_m2_s, 9.0 / (area * T), 1e-12 * r.rate_per_m2_s);
  EXPECT_NEAR(r.rate_uncertainty_per_m2_s, r.rate_per_m2_s / std::sqrt(8.0), 1e-12 * r.rate_per_m2_s);
  ASSERT_EQ(r.block_counts.size(), static_cast<std::size_t>(s.rate_blocks));
  std::int64_t sum = 0;
  for (auto c : r.block_counts) sum += c;
  EXPECT_EQ(sum, before_end);
  EXPECT_TRUE(r.steady) << "p = " << r.steadiness_p_value;
  // The same run as without the target up to its end, which then goes on.
  ASSERT_GT(full.run.events.size(), w.events.size());
  for (std::size_t k = 0; k < w.events.size(); ++k) {
    EXPECT_EQ(full.run.events[k].grain_id, w.events[k].grain_id) << k;
    EXPECT_EQ(full.run.events[k].time_s, w.events[k].time_s) << k;
  }
  EXPECT_GT(full.count_in_window, 2 * r.count_in_window);
  // Its rate agrees with the full run's within the combined 2-sigma Poisson interval.
  const double sigma = std::hypot(r.rate_uncertainty_per_m2_s, full.rate_uncertainty_per_m2_s);
  EXPECT_LT(std::fabs(r.rate_per_m2_s - full.rate_per_m2_s), 2.0 * sigma)
      << r.rate_per_m2_s << " vs " << full.rate_per_m2_s;
  EXPECT_LT(w.cost.steps, full.run.cost.steps);
  std::printf("target 10: %lld steps, %.4f s, rate %.4g +- %.2g; full: %lld steps, %lld in window, "
              "rate %.4g +- %.2g\n",
              static_cast<long long>(w.cost.steps), w.duration_s, r.rate_per_m2_s,
              r.rate_uncertainty_per_m2_s, static_cast<long long>(full.run.cost.steps),
              static_cast<long long>(full.count_in_window), full.rate_per_m2_s,
              full.rate_uncertainty_per_m2_s);
}

// Bad values name the field and the allowed range, in the spec and in the scene file.
TEST(RateTarget, BadTargetsNameTheFieldAndTheRange) {
  CaseSpec s = small_case();
  s.rate_target_takeoffs = 10;
  std::string e = spec_error(s);
  EXPECT_NE(e.find("case.rate_target_takeoffs"), std::string::npos) << e;
  EXPECT_NE(e.find("[25, 1000000000]"), std::string::npos) << e;
  s.rate_blocks = 10;
  s.rate_target_takeoffs = 25;
  e = spec_error(s);
  EXPECT_NE(e.find("[50, 1000000000]"), std::string::npos) << e;
  s.rate_target_takeoffs = 50;
  EXPECT_EQ(spec_error(s), "");
  s.rate_target_takeoffs = -1;
  EXPECT_NE(spec_error(s).find("case.rate_target_takeoffs"), std::string::npos);
  for (const nlohmann::json& bad : {nlohmann::json(-1), nlohmann::json(2.5), nlohmann::json("x")}) {
    nlohmann::json j = {{"case", {{"windows", {{"rate_target_takeoffs", bad}}}}}};
    try {
      parse_experiment_scene(j);
      ADD_FAILURE() << bad;
    } catch (const ConfigError& x) {
      EXPECT_NE(std::string(x.what()).find("/case/windows/rate_target_takeoffs"), std::string::npos)
          << x.what();
    }
  }
  const nlohmann::json ok = {{"case", {{"windows", {{"rate_target_takeoffs", 100}}}}}};
  EXPECT_EQ(parse_experiment_scene(ok).spec.rate_target_takeoffs, 100);
  WindRunOptions o;
  o.target_takeoffs = -1;
  EXPECT_THROW(run_wind(small_case(), small_bed(), 0.2, o), ConfigError);
}

TEST(Entrainment, FrozenDeepGrainsKeepCountsAndCutCost) {
  CaseSpec s = small_case();
  s.frozen_depth_d = 2.0;
  WindRunOptions o;
  o.duration_s = 0.015;
  const WindRun w = run_wind(s, small_bed(), kStrongWind, o);
  CaseSpec plain = small_case();
  const WindRun w0 = run_wind(plain, small_bed(), kStrongWind, o);
  EXPECT_GT(w.frozen_end, 0);
  EXPECT_GT(w.parked_end, 0);
  EXPECT_EQ(w.grains_start - w.grains_end, static_cast<std::int64_t>(w.events.size()));
  EXPECT_LT(w.cost.particle_steps, 0.7 * w0.cost.particle_steps);
  EXPECT_GT(w.events.size(), 0u);
}

TEST(Entrainment, ThresholdIsBracketedAndBisected) {  // also: the widening bracket
  CaseSpec s = small_threshold_case();
  ThresholdSearch q = coarse_search();
  const ThresholdResult t = find_threshold(s, small_bed(), q);
  EXPECT_TRUE(t.converged);
  EXPECT_LE(t.upper_m_s - t.lower_m_s, 0.1 * t.upper_m_s);
  EXPECT_DOUBLE_EQ(t.bracket_width_m_s, t.upper_m_s - t.lower_m_s);
  EXPECT_GT(t.t_crit_s, 0.0);
  EXPECT_LE(t.t_crit_s, s.threshold_window_s);
  // The probes agree with the bracket: nothing at or below lower, a take-off at upper.
  bool saw_upper = false;
  for (const ThresholdProbe& p : t.probes) {
    if (p.u_star_m_s <= t.lower_m_s) {
      EXPECT_FALSE(p.entrained) << p.u_star_m_s;
    }
    if (p.u_star_m_s == t.upper_m_s) {
      EXPECT_TRUE(p.entrained);
      EXPECT_DOUBLE_EQ(p.first_takeoff_s, t.t_crit_s);
      saw_upper = true;
    }
  }
  EXPECT_TRUE(saw_upper);
  // A widening bracket (ThresholdSearch::initial_growth) on the same bed.
  // Start at the threshold just found, with a first step of 1 + 2 tol: the same answer to within
  // the tolerance, in fewer probes (a guess within 20% is bracketed in two, then bisected once).
  q.u_star_guess_m_s = t.upper_m_s;
  q.initial_growth = 1.2;
  const ThresholdResult w = find_threshold(s, small_bed(), q);
  EXPECT_TRUE(w.converged);
  EXPECT_LT(w.probes.size(), t.probes.size());
  EXPECT_LE(w.probes.size(), 3u);
  EXPECT_LE(w.lower_m_s, t.upper_m_s);
  EXPECT_GE(w.upper_m_s, t.lower_m_s);
  // The steps between bracketing probes grow: 1.2, then 1.44, then capped at growth.
  q.u_star_guess_m_s = 0.6 * t.lower_m_s;
  const ThresholdResult far = find_threshold(s, small_bed(), q);
  ASSERT_GE(far.probes.size(), 3u);
  EXPECT_NEAR(far.probes[1].u_star_m_s / far.probes[0].u_star_m_s, 1.2, 1e-12);
  EXPECT_NEAR(far.probes[2].u_star_m_s / far.probes[1].u_star_m_s, 1.44, 1e-12);
  if (far.probes.size() >= 4 && !far.probes[2].entrained) {
    EXPECT_NEAR(far.probes[3].u_star_m_s / far.probes[2].u_star_m_s, 1.5, 1e-12);
  }
  q.initial_growth = 2.0;  // above growth
  try {
    find_threshold(s, small_bed(), q);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("threshold.initial_growth"), std::string::npos);
  }
}

TEST(Entrainment, ThresholdGuessFromTheSameBedFollowsEq12sForm) {
  CaseSpec s;  // sand 200 um
  auto sl = [&](double g) {
    CaseSpec t = s;
    t.bond_strength_G = g;
    return shao_lu_threshold_m_s(t);
  };
  s.bond_strength_G = 10.0;
  // Nothing known: Shao & Lu.
  int points = -1;
  EXPECT_DOUBLE_EQ(threshold_guess_m_s(s, {}, &points), sl(10.0));
  EXPECT_EQ(points, 0);
  threshold_guess_m_s(s, {{0.0, 0.2}, {0.0, 0.3}}, &points);  // one bond strength twice
  EXPECT_EQ(points, 1);
  threshold_guess_m_s(s, {{0.0, 0.2}, {5.0, 0.3}, {50.0, 0.9}}, &points);
  EXPECT_EQ(points, 2);
  // A bond strength given twice: the line goes on to the next one (u*t^2 = 0.04 at 0 G, 1 at 50 G).
  EXPECT_NEAR(threshold_guess_m_s(s, {{0.0, 0.2}, {0.0, 0.2}, {50.0, 1.0}}, &points),
              std::sqrt(0.04 + (1.0 - 0.04) / 50.0 * 10.0), 1e-12);
  EXPECT_EQ(points, 2);
  // One known: its u*t^2 plus Shao & Lu's change of u*t^2.
  const double u0 = 0.2;
  EXPECT_NEAR(threshold_guess_m_s(s, {{0.0, u0}}), std::sqrt(u0 * u0 + sl(10) * sl(10) - sl(0) * sl(0)), 1e-12);
  // Two known: the straight line of u*t^2 in F_Phi through them, in either order; a third,
  // farther point does not change it; bad entries are ignored.
  s.bond_strength_G = 50.0;
  const double u10 = 2.0;
  const double line = std::sqrt(u0 * u0 + (u10 * u10 - u0 * u0) / 10.0 * 50.0);
  EXPECT_NEAR(threshold_guess_m_s(s, {{0.0, u0}, {10.0, u10}}), line, 1e-12);
  EXPECT_NEAR(threshold_guess_m_s(s, {{10.0, u10}, {0.0, u0}, {-1.0, 3.0}, {5.0, -1.0}}), line, 1e-12);
  // The two nearest: 60 G and 10 G, u*t^2 = 9 and 4, so 8 at 50 G.
  EXPECT_NEAR(threshold_guess_m_s(s, {{10.0, u10}, {0.0, u0}, {60.0, 3.0}}), std::sqrt(8.0), 1e-12);
  // A line that falls (noisy points) never guesses below a threshold at a weaker bond.
  EXPECT_DOUBLE_EQ(threshold_guess_m_s(s, {{0.0, 1.0}, {10.0, 0.5}}), 1.0);
  // Interpolation between a weaker and a stronger bond.
  s.bond_strength_G = 5.0;
  EXPECT_NEAR(threshold_guess_m_s(s, {{0.0, u0}, {10.0, u10}}), std::sqrt(0.5 * (u0 * u0 + u10 * u10)), 1e-12);
}

TEST(Entrainment, SpecValidationNamesTheField) {
  CaseSpec s = small_case();
  s.bond_strength_G = -1.0;
  try {
    validate_case_spec(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("case.bond_strength_G"), std::string::npos);
  }
  s = small_case();
  s.frozen_depth_d = 1.0;
  EXPECT_THROW(validate_case_spec(s), ConfigError);
  s = small_case();
  s.rate_transient_s = s.rate_duration_s;
  EXPECT_THROW(validate_case_spec(s), ConfigError);
  s = small_case();
  s.trajectory_sample = 2;
  EXPECT_THROW(validate_case_spec(s), ConfigError);  // no trajectory_dir
  EXPECT_THROW(run_wind(small_case(), small_bed(), -0.1, WindRunOptions{}), ConfigError);
}

// The threshold window counts from the ramp's end: a probe runs ramp + window.
TEST(WindRamp, AProbeRunsTheRampAndThenTheWholeWindow) {
  CaseSpec s = small_case();
  s.wind_ramp_s = 0.01;
  s.threshold_window_s = 0.01;
  ThresholdSearch q;
  q.u_star_guess_m_s = 0.2;  // far below this bed's threshold (~0.6 m/s)
  q.max_probes = 2;
  try {
    find_threshold(s, small_bed(), q);
    FAIL() << "no bracket within 2 probes expected";
  } catch (const RuntimeError&) {
  }
  WindRunOptions o;
  o.duration_s = s.wind_ramp_s + threshold_window_length_s(s);
  o.stop_at_first_takeoff = true;
  const WindRun w = run_wind(s, small_bed(), 0.2, o);
  EXPECT_NEAR(w.duration_s, 0.02, 2e-6);
  EXPECT_TRUE(w.events.empty());
}

// Under a ramp the rest that ends a run is looked for only once the wind is steady: the run
// rests from the ramp's end on, never before, and its outcome is the full run's.
TEST(WindRamp, ARunEndsAtRestOnlyAfterTheRamp) {
  CaseSpec s = small_case();
  s.wind_ramp_s = 0.01;
  WindRunOptions o;
  o.duration_s = s.wind_ramp_s + 0.04;
  const WindRun full = run_wind(s, small_bed(), 0.2, o);
  o.stop_at_rest = true;
  const WindRun rest = run_wind(s, small_bed(), 0.2, o);
  EXPECT_TRUE(full.events.empty());
  ASSERT_TRUE(rest.ended_at_rest);
  EXPECT_GE(rest.at_rest_from_s, s.wind_ramp_s);
  EXPECT_TRUE(rest.events.empty());
  EXPECT_EQ(rest.grains_end, full.grains_end);
  EXPECT_LT(rest.cost.steps, full.cost.steps);
}

// H_bed = H0 - p d with the seed's p = 0.5 instead of the measured porosity: the start height
// moves by (p_measured - 0.5) d, exactly; the run starts from it.
TEST(BedPorosityReading, MovesTheStartHeightByTheDifferenceInPorosityTimesD) {
  const PreparedBed& b = small_bed();
  const double d = small_case().diameter_m, p = b.stats.porosity;
  EXPECT_EQ(start_bed_height_m(b.stats.h_bed_m, p, -1.0, d), b.stats.h_bed_m);
  EXPECT_NEAR(start_bed_height_m(b.stats.h_bed_m, p, 0.5, d) - b.stats.h_bed_m, (p - 0.5) * d,
              1e-15);
  EXPECT_NEAR(start_bed_height_m(b.stats.h_bed_m, p, 0.5, d), b.stats.h0_m - 0.5 * d, 1e-12 * d);
  CaseSpec s = small_case();
  WindRunOptions o;
  o.duration_s = 1e-4;
  const WindRun measured = run_wind(s, b, 0.2, o);
  s.h_bed_porosity = 0.5;
  const WindRun seed = run_wind(s, b, 0.2, o);
  EXPECT_NEAR(seed.h_bed_start_m - measured.h_bed_start_m, (p - 0.5) * d, 1e-15);
  EXPECT_LT(seed.h_bed_start_m, measured.h_bed_start_m);  // p ~ 0.38 < 0.5
}

TEST(ThresholdWindow, InUnitsOfSqrtDOverG) {
  CaseSpec s = small_case();
  EXPECT_EQ(threshold_window_length_s(s), s.threshold_window_s);
  s.threshold_window_t_ref = 20.0;
  EXPECT_DOUBLE_EQ(threshold_window_length_s(s),
                   20.0 * std::sqrt(s.diameter_m / entrain::common::kGravity_m_s2));
  const double d0 = s.diameter_m;
  s.diameter_m = 4 * d0;  // twice sqrt(d): twice the window
  EXPECT_DOUBLE_EQ(threshold_window_length_s(s),
                   40.0 * std::sqrt(d0 / entrain::common::kGravity_m_s2));
}

TEST(Entrainment, ShaoLuEstimateEq12) {
  CaseSpec s;
  // 0.111 sqrt((2650 - 1.225) / 1.225 * 9.8 * 2e-4) = 0.2307 m/s
  EXPECT_NEAR(shao_lu_threshold_m_s(s), 0.111 * std::sqrt(2648.775 / 1.225 * 9.8 * 2e-4), 1e-12);
  s.bond_strength_G = 10.0;
  const double m = M_PI / 6.0 * 8e-12 * 2650.0;
  const double gamma = 10.0 * m * 9.8 / 2e-4;
  EXPECT_NEAR(shao_lu_threshold_m_s(s),
              0.111 * std::sqrt(2648.775 / 1.225 * 9.8 * 2e-4 + gamma / (1.225 * 2e-4)), 1e-12);
}
