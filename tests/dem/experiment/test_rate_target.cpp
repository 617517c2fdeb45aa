// A rate run stopped at a target count of take-offs (docs/physics.md (part 2), "Rate"): the
// estimator of a count-stopped window is unbiased on drawn Poisson processes, and on the small
// test bed the run ends in the step of the window's N-th take-off with the rate of the run
// that goes on to its full duration, within its Poisson interval.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "dem/core/error.hpp"
#include "dem/experiment/case_json.hpp"
#include "dem/experiment/entrainment_case.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;

namespace {

CaseSpec small_case() {
  CaseSpec s;  // sand 200 um, Table 1; the bed of test_entrainment.cpp and test_bed.cpp
  s.box_x_d = 8.0;
  s.box_y_d = 8.0;
  s.box_z_d = 20.0;
  s.grain_count = 600;
  s.insert_height_d = 18.0;
  s.bed_seed = 7;
  return s;
}

const PreparedBed& small_bed() {
  static const PreparedBed b = prepare_bed(small_case(), ENTRAIN_EXP_TEST_CACHE);
  return b;
}

constexpr double kStrongWind = 1.6;  // far above this bed's threshold (about 0.6 m/s)

std::string message_of(const CaseSpec& s) {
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
  std::string e = message_of(s);
  EXPECT_NE(e.find("case.rate_target_takeoffs"), std::string::npos) << e;
  EXPECT_NE(e.find("[25, 1000000000]"), std::string::npos) << e;
  s.rate_blocks = 10;
  s.rate_target_takeoffs = 25;
  e = message_of(s);
  EXPECT_NE(e.find("[50, 1000000000]"), std::string::npos) << e;
  s.rate_target_takeoffs = 50;
  EXPECT_EQ(message_of(s), "");
  s.rate_target_takeoffs = -1;
  EXPECT_NE(message_of(s).find("case.rate_target_takeoffs"), std::string::npos);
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
