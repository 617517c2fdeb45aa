// The candidate forms' fits and the selection among them (docs/calibration.md, "Choosing the
// forms"), on synthetic campaigns drawn from a known form: each fit recovers its parameters,
// and the held-out selection picks the form the data came from.
#include "calibrate/fit/form_select.hpp"
#include "calibrate/fit/stats.hpp"
#include "common/rate_table.hpp"
#include "tests/calibrate/gsl_rng.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fit = entrain::cal::fit;

namespace {

using entrain::cal::testing::make_rng;
using entrain::cal::testing::RngPtr;

// The true forms of a synthetic campaign.
struct Truth {
  bool power_threshold = false;  // eq12-cohesion-power, else Eq. 12
  double A_N = 0.2, c_phi = 1.5, n_phi = 1.0;
  double threshold_scatter_ln = 0.03;
  double p_d = 0.0;  // eq12-diameter-power's exponent of (d / 1 mm), with power_threshold
  double p_d0 = 0.0;  // eq12-diameter-powers' own exponent of the cohesionless term
  bool ratio_rate = false;  // eq13-ratio-power, else Eq. 13
  double xi = 5e-3, m = 1.5;
  double q = 0.0;  // eq13-threshold-power's exponent (with ratio_rate)
  double exposure_m2_s = 2e-6;  // area x window: counts of some hundreds
  // A rate with its own law at every cohesion level (N_t at 200 um, power b), no global form:
  // N_e = N_t (200 um / d)^2.5 (u*/u*t)^b; used when not empty.
  std::map<double, std::pair<double, double>> level_law;
  bool weibull_speed = false, weibull_alpha = false;
  double speed_a = 0.1, speed_b = 0.25, speed_sigma_ln = 0.25, speed_k = 3.0;
  double alpha_median = 0.2, alpha_sigma_ln = 0.7, alpha_scale = 0.3, alpha_k = 1.6;
  std::size_t takeoffs_per_rate = 150;
  // A factor on the threshold at some (d, F_phi): thresholds that no law of d times a law of
  // F_phi follows, as the near-bed DEM's (docs/calibration.md, "Table 2 on the near-bed flow").
  std::map<std::pair<double, double>, double> threshold_factor;
};

constexpr double kRhoP = 2650.0, kRhoF = 1.225, kG = 9.8;

double true_threshold(const Truth& t, double d, double coh) {
  const auto f = t.threshold_factor.find({d, coh});
  const double factor = f == t.threshold_factor.end() ? 1.0 : f->second;
  if (t.power_threshold)
    return factor * fit::threshold_diameter_powers(t.A_N, t.c_phi, t.n_phi, t.p_d, t.p_d0, d, kRhoP, coh, kRhoF, kG);
  return factor * t.A_N * fit::shao_lu_regressor(d, kRhoP, coh, kRhoF, kG);
}

double true_rate(const Truth& t, double u, double ut, double d, double coh) {
  if (!t.level_law.empty()) {
    const auto [n_t, b] = t.level_law.at(coh);
    return u > ut ? n_t * std::pow(2e-4 / d, 2.5) * std::pow(u / ut, b) : 0.0;
  }
  return fit::rate_threshold_power(t.xi, t.ratio_rate ? t.m : 0.0, t.q, u, ut, d, kG);
}

double draw_weibull(gsl_rng* r, double scale, double k) { return gsl_ran_weibull(r, scale, k); }

// One record: the bed's threshold about the law, Poisson counts at u* = 1.3, 1.7, 2.2 times the
// law's threshold, take-offs from the true shapes.
fit::BedRecord record(const Truth& t, double d, double coh, int repeat, gsl_rng* r) {
  fit::BedRecord b;
  b.material = "sand";
  b.density_kg_m3 = kRhoP;
  b.diameter_m = d;
  b.cohesion_G = coh;
  b.repeat = repeat;
  b.bed_key = "d" + std::to_string(d) + "-r" + std::to_string(repeat);
  b.threshold_found = true;
  const double ut = true_threshold(t, d, coh);
  b.u_star_t_m_s = ut * std::exp(gsl_ran_gaussian(r, t.threshold_scatter_ln));
  for (double level : {1.3, 1.7, 2.2}) {
    fit::RatePoint p;
    p.u_star_m_s = level * ut;
    const double n = double(gsl_ran_poisson(r, t.exposure_m2_s * true_rate(t, p.u_star_m_s, ut, d, coh)));
    p.rate_per_m2_s = n / t.exposure_m2_s;
    p.rate_sigma_per_m2_s = std::sqrt(std::max(n, 1.0)) / t.exposure_m2_s;
    const double med = t.speed_a + t.speed_b * p.u_star_m_s;
    for (std::size_t k = 0; k < t.takeoffs_per_rate; ++k) {
      fit::Takeoff o;
      o.speed_m_s = t.weibull_speed ? draw_weibull(r, med / std::pow(std::log(2.0), 1.0 / t.speed_k), t.speed_k)
                                    : gsl_ran_lognormal(r, std::log(med), t.speed_sigma_ln);
      o.alpha_rad = t.weibull_alpha ? draw_weibull(r, t.alpha_scale, t.alpha_k)
                                    : gsl_ran_lognormal(r, std::log(t.alpha_median), t.alpha_sigma_ln);
      o.beta_rad = gsl_ran_gaussian(r, 0.1);
      p.takeoffs.push_back(o);
    }
    p.events = p.takeoffs.size();
    b.rates.push_back(p);
  }
  return b;
}

// A campaign: `repeats` beds per diameter, each carrying every cohesion level (one physical bed
// per repeat and diameter).
std::vector<fit::BedRecord> campaign(const Truth& t, const std::vector<double>& cohesions, int repeats,
                                     unsigned long seed, const std::vector<double>& diameters = {2e-4}) {
  auto rng = make_rng(seed);
  std::vector<fit::BedRecord> out;
  for (double d : diameters)
    for (int k = 0; k < repeats; ++k)
      for (double coh : cohesions) out.push_back(record(t, d, coh, k, rng.get()));
  return out;
}

fit::FormSelection select(const std::vector<fit::BedRecord>& beds) {
  std::vector<const fit::BedRecord*> p;
  for (const auto& b : beds) p.push_back(&b);
  fit::FitOptions o;
  o.bootstrap_replicates = 40;
  return fit::select_forms(p, o);
}

double param(const fit::FormCandidate& c, const std::string& name) {
  for (const auto& p : c.params)
    if (p.name == name) return p.estimate.value;
  ADD_FAILURE() << c.form << " has no " << name;
  return NAN;
}

const fit::LawSelection& law(const fit::FormSelection& s, fit::Law l) {
  for (const auto& ls : s.laws)
    if (ls.law == l) return ls;
  throw std::runtime_error("no law");
}

}  // namespace

TEST(FormStats, Minimize1dFindsTheMinimum) {
  EXPECT_NEAR(fit::minimize_1d([](double x) { return (x - 2.0) * (x - 2.0); }, 0.0, 5.0), 2.0, 1e-6);
  EXPECT_NEAR(fit::minimize_1d([](double x) { return std::pow(std::log(x / 30.0), 2); }, 0.1, 1e3, true), 30.0, 1e-4);
  // The grid keeps the global minimum of a function with two wells.
  auto two = [](double x) { return std::min((x - 1.0) * (x - 1.0) + 0.5, (x - 4.0) * (x - 4.0)); };
  EXPECT_NEAR(fit::minimize_1d(two, 0.0, 5.0), 4.0, 1e-6);
  EXPECT_THROW(fit::minimize_1d(two, 1.0, 1.0), std::invalid_argument);
}

TEST(FormStats, WeibullHandValuesAndRecovery) {
  // By hand: f(1; 2, 1.5) = (1.5/2) (1/2)^0.5 exp(-(1/2)^1.5) = 0.3738...; F = 1 - exp(-0.35355).
  EXPECT_NEAR(std::exp(fit::weibull_log_pdf(1.0, 2.0, 1.5)), 0.75 * std::sqrt(0.5) * std::exp(-std::pow(0.5, 1.5)), 1e-14);
  EXPECT_NEAR(fit::weibull_cdf(1.0, 2.0, 1.5), 1.0 - std::exp(-std::pow(0.5, 1.5)), 1e-14);
  auto rng = make_rng(3);
  std::vector<double> x(20000), r(20000);
  for (double& v : x) v = gsl_ran_weibull(rng.get(), 0.3, 1.6);
  const fit::WeibullFit f = fit::fit_weibull(x);
  EXPECT_NEAR(f.scale, 0.3, 0.3 * 0.02);
  EXPECT_NEAR(f.shape_k, 1.6, 1.6 * 0.03);
  EXPECT_GT(f.ks.p_value, 1e-3);
  for (double& v : r) v = gsl_ran_weibull(rng.get(), std::pow(std::log(2.0), -1.0 / 3.0), 3.0);
  EXPECT_NEAR(fit::fit_weibull_unit_median(r).shape_k, 3.0, 3.0 * 0.03);
  EXPECT_THROW(fit::fit_weibull({1.0}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(fit::aic(-10.0, 3), 26.0);
  EXPECT_DOUBLE_EQ(fit::bic(-10.0, 3, 100), 3.0 * std::log(100.0) + 20.0);
}

// Data from the generalised forms: each fit recovers its parameters, and the selection picks
// every true form.
TEST(FormSelection, RecoversAndSelectsTheGeneralisedForms) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 0.6;
  t.ratio_rate = true;
  t.weibull_speed = true;
  t.weibull_alpha = true;
  const auto beds = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 11);
  const fit::FormSelection s = select(beds);
  const auto& thr = law(s, fit::Law::threshold);
  ASSERT_EQ(thr.candidates[thr.selected].form, "eq12-cohesion-power") << thr.reason;
  const auto& tc = thr.candidates[thr.selected];
  // On one diameter's four nodes the table has one parameter more than the law and wins AIC by
  // chance here (2 ln L up by 4.8, p = 0.03): the lack-of-fit test at 1% keeps the true law.
  ASSERT_EQ(thr.candidates.back().form, "threshold-table");
  EXPECT_LT(thr.candidates.back().aic, tc.aic - 2.0);
  EXPECT_EQ(tc.k, 4);  // three non-zero levels: n_phi fitted
  EXPECT_NEAR(param(tc, "A_N"), 0.2, 0.2 * 0.03);
  EXPECT_NEAR(param(tc, "c_phi"), 1.5, 1.5 * 0.15);
  EXPECT_NEAR(param(tc, "n_phi"), 0.6, 0.06);
  EXPECT_TRUE(std::isfinite(tc.heldout_cohesion));  // four cohesion levels: that split runs too
  const auto& rate = law(s, fit::Law::rate);
  // eq13-threshold-power contains the true form at q = 0; it may be chosen where its q takes
  // up the fitted threshold law's small bias across the cohesion levels, and then q is near 0.
  const std::string rate_form = rate.candidates[rate.selected].form;
  ASSERT_TRUE(rate_form == "eq13-ratio-power" || rate_form == "eq13-threshold-power") << rate.reason;
  if (rate_form == "eq13-threshold-power") {
    EXPECT_NEAR(param(rate.candidates[rate.selected], "q"), 0.0, 0.1);
  }
  // The true form's own fit recovers the truth; the selected one has the same m.
  const auto& ratio = rate.candidates[1];
  ASSERT_EQ(ratio.form, "eq13-ratio-power");
  EXPECT_NEAR(param(ratio, "m"), 1.5, 0.2);
  EXPECT_NEAR(param(ratio, "xi"), 5e-3, 5e-3 * 0.15);
  EXPECT_NEAR(param(rate.candidates[rate.selected], "m"), 1.5, 0.2);
  const auto& sp = law(s, fit::Law::takeoff_speed);
  ASSERT_EQ(sp.candidates[sp.selected].form, "weibull") << sp.reason;
  EXPECT_NEAR(param(sp.candidates[sp.selected], "shape_k"), 3.0, 0.15);
  EXPECT_NEAR(param(sp.candidates[sp.selected], "b"), 0.25, 0.25 * 0.1);
  const auto& al = law(s, fit::Law::takeoff_angle_alpha);
  ASSERT_EQ(al.candidates[al.selected].form, "weibull") << al.reason;
  EXPECT_NEAR(param(al.candidates[al.selected], "scale_rad"), 0.3, 0.3 * 0.03);
  EXPECT_NEAR(param(al.candidates[al.selected], "shape_k"), 1.6, 1.6 * 0.04);
  // The selected forms carry bootstrap intervals around their values.
  for (const auto& p : tc.params) {
    EXPECT_LE(p.estimate.ci.lo, p.estimate.value) << p.name;
    EXPECT_GE(p.estimate.ci.hi, p.estimate.value) << p.name;
  }
  EXPECT_FALSE(s.seed_forms_only());
}

// Rates that grow with the bed's hold (q = 0.8: a bed four times harder to start loses 3 times
// as many grains at the same u*/u*t) select eq13-threshold-power and recover q and m.
TEST(FormSelection, SelectsTheThresholdPowerWhenTheRateGrowsWithTheHold) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 0.6;
  t.ratio_rate = true;
  t.q = 0.8;
  t.xi = 5e-4;
  const auto beds = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 13);
  const fit::FormSelection s = select(beds);
  const auto& rate = law(s, fit::Law::rate);
  ASSERT_EQ(rate.candidates[rate.selected].form, "eq13-threshold-power") << rate.reason;
  const auto& c = rate.candidates[rate.selected];
  EXPECT_NEAR(param(c, "q"), 0.8, 0.1);
  EXPECT_NEAR(param(c, "m"), 1.5, 0.25);
  EXPECT_LT(c.heldout_bed, rate.candidates[1].heldout_bed);
  EXPECT_LT(c.heldout_cohesion, rate.candidates[1].heldout_cohesion);
  for (const auto& p : c.params) {
    EXPECT_LE(p.estimate.ci.lo, p.estimate.value) << p.name;
    EXPECT_GE(p.estimate.ci.hi, p.estimate.value) << p.name;
  }
}

// Rates whose power of u*/u*t and rate at the threshold change from level to level as the
// DEM's do (4.5 without a bond, 1.6-1.8 at 2-10 G, 0.9 at 30 G) follow no global form: the
// power table is selected, its nodes recover each level's law, and the fitted table reproduces
// the truth at the nodes.
TEST(FormSelection, SelectsThePowerTableWhereEachLevelHasItsOwnLaw) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 0.6;
  t.exposure_m2_s = 1e-4;  // counts of tens to thousands, as the DEM's
  t.level_law = {{0.0, {2e6, 4.5}}, {2.0, {5e7, 1.6}}, {10.0, {3e8, 1.8}}, {30.0, {1e9, 0.9}}};
  const auto beds = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 15, {2e-4, 4e-4});
  const fit::FormSelection s = select(beds);
  const auto& rate = law(s, fit::Law::rate);
  ASSERT_EQ(rate.candidates[rate.selected].form, "power-table") << rate.reason;
  const auto& c = rate.candidates[rate.selected];
  EXPECT_EQ(c.k, 16);  // 2 diameters x 4 levels, two parameters each
  EXPECT_LT(c.heldout_bed, rate.candidates[2].heldout_bed);
  std::vector<entrain::common::RateNode> nodes;
  for (int i = 0; i < 8; ++i) {
    const std::string at = "nodes/" + std::to_string(i) + "/";
    const double d = param(c, at + "d_m"), coh = param(c, at + "cohesion_G");
    const double b = param(c, at + "exponent");
    EXPECT_NEAR(b, t.level_law.at(coh).second, 0.3) << d << " m, " << coh << " G";
    nodes.push_back({d, param(c, at + "threshold_over_sqrt_gd"), param(c, at + "rate_at_threshold_per_m2_s"), b});
    for (const auto& p : c.params)
      if (p.name == at + "exponent" || p.name == at + "rate_at_threshold_per_m2_s") {
        EXPECT_LE(p.estimate.ci.lo, p.estimate.value) << p.name;
        EXPECT_GE(p.estimate.ci.hi, p.estimate.value) << p.name;
      }
  }
  // At 1.7 times each node's threshold the table gives the truth there to within 15% (the
  // node's threshold is the fitted law's, a few percent from the truth's).
  const entrain::common::RateTable table = entrain::common::rate_table(nodes, kG);
  for (const auto& n : nodes) {
    const double ut = n.threshold_over_sqrt_gd * std::sqrt(kG * n.d_m);
    double coh = 0.0;
    for (int i = 0; i < 8; ++i)
      if (param(c, "nodes/" + std::to_string(i) + "/d_m") == n.d_m &&
          param(c, "nodes/" + std::to_string(i) + "/threshold_over_sqrt_gd") == n.threshold_over_sqrt_gd)
        coh = param(c, "nodes/" + std::to_string(i) + "/cohesion_G");
    const double truth = true_rate(t, 1.7 * ut, true_threshold(t, n.d_m, coh), n.d_m, coh);
    EXPECT_NEAR(entrain::common::rate_power_table(table, kG, 1.7 * ut, ut, n.d_m), truth, 0.15 * truth)
        << n.d_m << " m, " << coh << " G";
  }
}

// The table's nodes follow the steady runs where those span two u* or more: a window whose rate
// changed within it (here 3x the law, flagged not steady) does not bend its node's power, which
// it does when flagged steady; a node with one steady u* is fitted to all its runs and stays
// determined.
TEST(FormSelection, PowerTableNodesFollowTheSteadyRuns) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 0.6;
  t.exposure_m2_s = 1e-4;
  t.level_law = {{0.0, {2e6, 4.5}}, {2.0, {5e7, 1.6}}, {10.0, {3e8, 1.8}}, {30.0, {1e9, 0.9}}};
  const auto truth = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 15, {2e-4, 4e-4});
  auto spoiled = [&](bool flag_unsteady) {
    auto beds = truth;
    for (auto& b : beds) {
      if (b.cohesion_G == 10.0) {
        fit::RatePoint& top = b.rates.back();  // 2.2 u*t: the rate grew through the window
        top.rate_per_m2_s *= 3.0;
        top.rate_sigma_per_m2_s *= std::sqrt(3.0);
        top.steady = !flag_unsteady;
      }
      if (b.cohesion_G == 2.0)  // one steady u* (1.3 u*t) left at this node
        for (std::size_t i = 1; i < b.rates.size(); ++i) b.rates[i].steady = false;
    }
    return beds;
  };
  // The power table's node powers at one cohesion level, selected or not.
  auto node_exponent = [](const fit::FormSelection& s, double coh) {
    std::vector<double> b;
    for (const auto& c : law(s, fit::Law::rate).candidates)
      if (c.form == "power-table")
        for (int i = 0; i < 8; ++i) {
          const std::string at = "nodes/" + std::to_string(i) + "/";
          if (param(c, at + "cohesion_G") == coh) b.push_back(param(c, at + "exponent"));
        }
    EXPECT_EQ(b.size(), 2u);  // one node per diameter
    return b;
  };
  const auto beds_flagged = spoiled(true);
  const fit::FormSelection flagged = select(beds_flagged);
  const auto& rate = law(flagged, fit::Law::rate);
  EXPECT_EQ(rate.candidates[rate.selected].form, "power-table") << rate.reason;
  for (double b : node_exponent(flagged, 10.0)) EXPECT_NEAR(b, 1.8, 0.3);
  for (double b : node_exponent(flagged, 2.0)) EXPECT_NEAR(b, 1.6, 0.3);  // all runs: still determined
  const auto beds_unflagged = spoiled(false);
  const fit::FormSelection unflagged = select(beds_unflagged);
  for (double b : node_exponent(unflagged, 10.0)) EXPECT_GT(b, 1.8 + 0.5);
}

// Thresholds that grow faster with d than Eq. 12's sqrt(d) (p_d = 0.6, as the DEM's do) select
// eq12-diameter-power over four diameters and recover p_d; one diameter cannot determine it.
TEST(FormSelection, SelectsTheDiameterPowerWhenThresholdsGrowFasterWithD) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 0.6;
  t.p_d = 0.6;
  const auto beds = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 14, {2e-4, 3e-4, 4e-4, 6e-4});
  const fit::FormSelection s = select(beds);
  const auto& thr = law(s, fit::Law::threshold);
  ASSERT_EQ(thr.candidates[thr.selected].form, "eq12-diameter-power") << thr.reason;
  const auto& c = thr.candidates[thr.selected];
  EXPECT_EQ(c.k, 5);
  EXPECT_NEAR(param(c, "p_d"), 0.6, 0.05);
  EXPECT_NEAR(param(c, "n_phi"), 0.6, 0.06);
  EXPECT_NEAR(param(c, "c_phi"), 1.5, 1.5 * 0.15);
  EXPECT_NEAR(param(c, "A_N"), 0.2, 0.2 * 0.05);
  EXPECT_LT(c.heldout_diameter, thr.candidates[1].heldout_diameter);
  const auto one_d = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 14);
  const fit::FormSelection s1 = select(one_d);
  const auto& thr1 = law(s1, fit::Law::threshold);
  EXPECT_FALSE(thr1.candidates[2].identifiable);
  EXPECT_NE(thr1.candidates[thr1.selected].form, "eq12-diameter-power");
}

// Cohesionless thresholds that grow faster with d than bonded ones (p_d0 = 0.35 on top of
// p_d = 0.35, as the DEM's: d^1.2 against d^0.85) select eq12-diameter-powers and recover both.
TEST(FormSelection, SelectsTheDiameterPowersWhenTheCohesionlessGrowFaster) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 1.2;
  t.c_phi = 1.4;
  t.p_d = 0.35;
  t.p_d0 = 0.35;
  const auto beds = campaign(t, {0.0, 2.0, 10.0, 50.0}, 5, 16, {2e-4, 3e-4, 4e-4, 6e-4});
  const fit::FormSelection s = select(beds);
  const auto& thr = law(s, fit::Law::threshold);
  ASSERT_EQ(thr.candidates[thr.selected].form, "eq12-diameter-powers") << thr.reason;
  const auto& c = thr.candidates[thr.selected];
  EXPECT_EQ(c.k, 6);
  EXPECT_NEAR(param(c, "p_d0"), 0.35, 0.06);
  EXPECT_NEAR(param(c, "p_d"), 0.35, 0.06);
  EXPECT_NEAR(param(c, "n_phi"), 1.2, 0.15);
  EXPECT_LT(c.heldout_diameter, thr.candidates[2].heldout_diameter);
  for (const auto& p : c.params) {
    EXPECT_LE(p.estimate.ci.lo, p.estimate.value) << p.name;
    EXPECT_GE(p.estimate.ci.hi, p.estimate.value) << p.name;
  }
}

// Thresholds that no law follows (a quarter off the generalised Eq. 12 at three of sixteen nodes,
// in both directions): every law lacks fit, the threshold table is selected, and its nodes are the
// mean threshold of each node's beds.
TEST(FormSelection, SelectsTheThresholdTableWhereNoLawFollowsTheNodes) {
  Truth t;
  t.power_threshold = true;
  t.n_phi = 1.2;
  t.p_d = 0.35;
  t.ratio_rate = true;
  t.threshold_factor = {{{4e-4, 2.0}, 1.3}, {{6e-4, 10.0}, 0.75}, {{2e-4, 50.0}, 1.25}};
  const std::vector<double> diameters{2e-4, 3e-4, 4e-4, 6e-4}, cohesions{0.0, 2.0, 10.0, 50.0};
  const auto beds = campaign(t, cohesions, 5, 17, diameters);
  const fit::FormSelection s = select(beds);
  const auto& thr = law(s, fit::Law::threshold);
  ASSERT_EQ(thr.candidates[thr.selected].form, "threshold-table") << thr.reason;
  EXPECT_NE(thr.reason.find("lacks fit"), std::string::npos) << thr.reason;
  const auto& c = thr.candidates[thr.selected];
  EXPECT_TRUE(c.tabulated);
  EXPECT_EQ(c.k, 17);  // 16 nodes and the scatter
  for (std::size_t i = 0; i < 16; ++i) {
    const std::string at = "nodes/" + std::to_string(i) + "/";
    const double d = param(c, at + "d_m"), coh = param(c, at + "cohesion_G");
    EXPECT_EQ(d, diameters[i / 4]);
    EXPECT_EQ(coh, cohesions[i % 4]);
    double sum = 0.0;
    int n = 0;
    for (const auto& b : beds)
      if (b.diameter_m == d && b.cohesion_G == coh) {
        sum += b.u_star_t_m_s;
        ++n;
      }
    EXPECT_NEAR(param(c, at + "u_star_t_m_s"), sum / n, 1e-12 * sum / n) << d << " m, " << coh << " G";
    for (const auto& p : c.params)
      if (p.name == at + "u_star_t_m_s") {
        EXPECT_LE(p.estimate.ci.lo, p.estimate.value) << p.name;
        EXPECT_GE(p.estimate.ci.hi, p.estimate.value) << p.name;
      }
  }
  // The rate law is read at the table's thresholds, about which the rate data were drawn: the
  // ratio power recovers the true m.
  EXPECT_NEAR(param(law(s, fit::Law::rate).candidates[1], "m"), 1.5, 0.2);
}

// A bond never lowers the threshold: where a node's beds do (here 10 G at half its law), the
// table pools it with the weaker bond before it, weighted by beds, so that the table rises with
// F_phi as the format requires.
TEST(FormSelection, ThresholdTableNodesRiseWithTheBond) {
  Truth t;
  t.power_threshold = true;
  t.threshold_factor = {{{2e-4, 10.0}, 0.45}};
  const auto beds = campaign(t, {0.0, 2.0, 10.0, 30.0}, 5, 18, {2e-4, 4e-4});
  const fit::FormSelection s = select(beds);
  const auto& table = law(s, fit::Law::threshold).candidates.back();
  ASSERT_EQ(table.form, "threshold-table");
  ASSERT_TRUE(table.identifiable);
  auto mean_at = [&](double coh) {
    double sum = 0.0;
    int n = 0;
    for (const auto& b : beds)
      if (b.diameter_m == 2e-4 && b.cohesion_G == coh) {
        sum += b.u_star_t_m_s;
        ++n;
      }
    return sum / n;
  };
  ASSERT_LT(mean_at(10.0), mean_at(2.0));  // the data fall
  const double pooled = 0.5 * (mean_at(2.0) + mean_at(10.0));  // five beds each
  EXPECT_NEAR(param(table, "nodes/1/u_star_t_m_s"), pooled, 1e-12 * pooled);
  EXPECT_NEAR(param(table, "nodes/2/u_star_t_m_s"), pooled, 1e-12 * pooled);
  EXPECT_NEAR(param(table, "nodes/0/u_star_t_m_s"), mean_at(0.0), 1e-12 * mean_at(0.0));
  EXPECT_NEAR(param(table, "nodes/3/u_star_t_m_s"), mean_at(30.0), 1e-12 * mean_at(30.0));
}

// Data from the seed's forms: the seed's forms stay, their fits recover the truth.
TEST(FormSelection, KeepsTheSeedFormsOnSeedData) {
  Truth t;
  const auto beds = campaign(t, {0.0, 2.0, 10.0}, 5, 12);
  const fit::FormSelection s = select(beds);
  for (const auto& ls : s.laws) EXPECT_EQ(ls.selected, 0u) << ls.candidates[1].form << ": " << ls.reason;
  EXPECT_TRUE(s.seed_forms_only());
  EXPECT_NEAR(param(law(s, fit::Law::threshold).candidates[0], "A_N"), 0.2, 0.2 * 0.02);
  EXPECT_NEAR(param(law(s, fit::Law::rate).candidates[0], "xi"), 5e-3, 5e-3 * 0.05);
  EXPECT_NEAR(param(law(s, fit::Law::takeoff_speed).candidates[0], "sigma_ln"), 0.25, 0.01);
  EXPECT_NEAR(param(law(s, fit::Law::takeoff_angle_alpha).candidates[0], "sigma_ln"), 0.7, 0.03);
}

// With n_phi = 1 Eq. 12 is the generalised form at c_phi = (pi/6) rho_p / (rho_p - rho_f): two
// cohesion levels fix n_phi at 1 and the fit finds that c_phi on noiseless data.
TEST(FormSelection, CohesionPowerContainsEq12) {
  Truth t;
  t.threshold_scatter_ln = 1e-9;
  const auto beds = campaign(t, {0.0, 5.0}, 4, 13);
  const fit::FormSelection s = select(beds);
  const auto& thr = law(s, fit::Law::threshold);
  const auto& c = thr.candidates[1];
  EXPECT_EQ(c.k, 3);
  EXPECT_EQ(param(c, "n_phi"), 1.0);
  EXPECT_NEAR(param(c, "c_phi"), (M_PI / 6.0) * kRhoP / (kRhoP - kRhoF), 1e-5);
  EXPECT_NEAR(param(c, "A_N"), 0.2, 1e-7);
}

// Too few beds to hold one out: the seed's forms, whatever the data.
TEST(FormSelection, SmallCampaignKeepsTheSeedForms) {
  Truth t;
  t.power_threshold = true;
  t.weibull_alpha = true;
  const auto beds = campaign(t, {0.0, 2.0}, 2, 14);
  const fit::FormSelection s = select(beds);
  EXPECT_TRUE(s.seed_forms_only());
  EXPECT_NE(s.laws[0].reason.find("fewer than 3 beds"), std::string::npos) << s.laws[0].reason;
}
