// The rate-defined threshold against a power law it must read exactly, its flags, and its
// errors (calibrate/fit/rate_threshold.hpp).
#include "calibrate/fit/rate_threshold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fit = entrain::cal::fit;

namespace {

fit::RatePoint run(double u, double n, std::size_t events = 10) {
  fit::RatePoint p;
  p.u_star_m_s = u;
  p.rate_per_m2_s = n;
  p.events = events;
  return p;
}

// N = 1e6 (u / 0.3)^8: the power the rate law takes near a cohesionless node.
double power_rate(double u) { return 1e6 * std::pow(u / 0.3, 8.0); }
double power_u(double n) { return 0.3 * std::pow(n / 1e6, 1.0 / 8.0); }

std::vector<fit::RatePoint> power_runs() {
  std::vector<fit::RatePoint> r;
  for (double u : {0.33, 0.25, 0.29, 0.40}) r.push_back(run(u, power_rate(u)));  // unsorted on purpose
  return r;
}

}  // namespace

TEST(RateThreshold, ReadsAPowerLawExactlyBetweenItsRuns) {
  const double n_ref = power_rate(0.31);
  fit::RateThreshold t = fit::rate_defined_threshold(power_runs(), n_ref);
  EXPECT_EQ(t.reading, fit::RateReading::interpolated);
  EXPECT_EQ(t.runs_used, 4u);
  EXPECT_NEAR(t.u_star_m_s, 0.31, 1e-12);
}

TEST(RateThreshold, ExtrapolatesAlongTheNearestTwoRunsAndSaysSo) {
  const double below = 10.0, above = power_rate(0.5);
  fit::RateThreshold lo = fit::rate_defined_threshold(power_runs(), below);
  EXPECT_EQ(lo.reading, fit::RateReading::extrapolated_below);
  EXPECT_NEAR(lo.u_star_m_s, power_u(below), 1e-12);
  fit::RateThreshold hi = fit::rate_defined_threshold(power_runs(), above);
  EXPECT_EQ(hi.reading, fit::RateReading::extrapolated_above);
  EXPECT_NEAR(hi.u_star_m_s, 0.5, 1e-12);
}

TEST(RateThreshold, RunsWithoutATakeoffBoundTheRateOnlyAndAreLeftOut) {
  std::vector<fit::RatePoint> r = power_runs();
  r.push_back(run(0.20, 0.0, 0));  // nothing lifted at 0.20 m/s
  r.push_back(run(0.22, 5.0, 0));  // a rate without events is not a measurement either
  fit::RateThreshold t = fit::rate_defined_threshold(r, 10.0);
  EXPECT_EQ(t.runs_used, 4u);
  EXPECT_EQ(t.reading, fit::RateReading::extrapolated_below);
  EXPECT_NEAR(t.u_star_m_s, power_u(10.0), 1e-12);
}

TEST(RateThreshold, NeedsTwoRunsWithTakeoffs) {
  std::vector<fit::RatePoint> r = {run(0.3, 1e6), run(0.25, 0.0, 0)};
  fit::RateThreshold t = fit::rate_defined_threshold(r, 10.0);
  EXPECT_EQ(t.reading, fit::RateReading::none);
  EXPECT_TRUE(std::isnan(t.u_star_m_s));
  EXPECT_EQ(fit::rate_reading_name(t.reading), "none");
}

TEST(RateThreshold, TwoLowestRunsThatDoNotRiseGiveNoExtrapolation) {
  // Single take-offs near the threshold: 0.24 m/s measured below 0.22 m/s.
  std::vector<fit::RatePoint> r = {run(0.22, 7.3e4, 1), run(0.24, 6.5e4, 1), run(0.29, 1.5e6), run(0.33, 4.5e6)};
  fit::RateThreshold t = fit::rate_defined_threshold(r, 10.0);
  EXPECT_EQ(t.reading, fit::RateReading::none);
  EXPECT_TRUE(std::isnan(t.u_star_m_s));
  fit::RateThreshold between = fit::rate_defined_threshold(r, 1e6);
  EXPECT_EQ(between.reading, fit::RateReading::interpolated);
  EXPECT_GT(between.u_star_m_s, 0.24);
  EXPECT_LT(between.u_star_m_s, 0.29);
}

TEST(RateThreshold, TheFirstRunAtOrAboveTheReferenceBoundsANoisyCurve) {
  // 0.29 m/s measured above 0.33 m/s: the crossing is the first one from below.
  std::vector<fit::RatePoint> r = {run(0.25, 100.0), run(0.29, 1000.0), run(0.33, 500.0), run(0.40, 1e4)};
  fit::RateThreshold t = fit::rate_defined_threshold(r, 300.0);
  EXPECT_EQ(t.reading, fit::RateReading::interpolated);
  EXPECT_GT(t.u_star_m_s, 0.25);
  EXPECT_LT(t.u_star_m_s, 0.29);
}

TEST(RateThreshold, RefusesAReferenceRateThatIsNotPositive) {
  EXPECT_THROW(fit::rate_defined_threshold(power_runs(), 0.0), std::invalid_argument);
  EXPECT_THROW(fit::rate_defined_threshold(power_runs(), -1.0), std::invalid_argument);
  EXPECT_THROW(fit::rate_defined_threshold(power_runs(), NAN), std::invalid_argument);
}

TEST(RateThreshold, TheSeedsDefinitionReadsTheRateWithAnEvenChanceOfAFirstTakeoff) {
  const double area = 800 * 200e-6 * 200e-6, window = 0.1;  // the production box of sand 200 um
  const double n = fit::first_takeoff_equivalent_rate_per_m2_s(area, window);
  EXPECT_NEAR(1.0 - std::exp(-n * area * window), 0.5, 1e-12);
  EXPECT_NEAR(n, 2.166e5, 1e2);
  // Four times the area or twice the window: a quarter or a half of the rate.
  EXPECT_NEAR(fit::first_takeoff_equivalent_rate_per_m2_s(4 * area, window), n / 4, 1e-9 * n);
  EXPECT_NEAR(fit::first_takeoff_equivalent_rate_per_m2_s(area, 2 * window), n / 2, 1e-9 * n);
  EXPECT_THROW(fit::first_takeoff_equivalent_rate_per_m2_s(0.0, window), std::invalid_argument);
  EXPECT_THROW(fit::first_takeoff_equivalent_rate_per_m2_s(area, -1.0), std::invalid_argument);
}
