// Scheme format version 2 (docs/scheme-format.md, "Version 2 forms"): the named threshold, rate
// and launch forms against hand-computed values and their analytic moments, the launch
// reference height, reproducibility of the new draws, and the version 2 parse errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/constants.hpp"
#include "entrain/entrain.h"
#include "entrain/entrain.hpp"

namespace {

constexpr double kDeg = entrain::common::kRadPerDegree;
const std::string kFormsPath = ENTRAIN_TEST_DATA_DIR "/forms-v2.json";
const std::string kVersion1Path = ENTRAIN_TEST_DATA_DIR "/table3-version1.json";

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The forms file with the first `from` replaced by `to`.
std::string forms_with(const std::string& from, const std::string& to) {
  std::string t = slurp(kFormsPath);
  const auto pos = t.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) t.replace(pos, from.size(), to);
  return t;
}

struct Loaded {
  entrain_scheme* s = nullptr;
  entrain_error e{};
  entrain_status st = ENTRAIN_OK;
  explicit Loaded(const std::string& text) { st = entrain_scheme_load_buffer(text.data(), text.size(), &s, &e); }
  ~Loaded() { entrain_scheme_free(s); }
  int material(const char* name) {
    int m = -1;
    EXPECT_EQ(entrain_scheme_material_index(s, name, &m, nullptr), ENTRAIN_OK) << name;
    return m;
  }
};

// The forms file with its cohesion-power threshold turned into `form`, `fields` after n_phi.
std::string threshold_form_with(const std::string& form, const std::string& fields) {
  std::string t = forms_with("\"form\": \"eq12-cohesion-power\"", "\"form\": \"" + form + "\"");
  const auto pos = t.find("\"n_phi\": 0.5");
  t.replace(pos, 12, "\"n_phi\": 0.5" + fields);
  return t;
}

// Two schemes whose material m gives the same thresholds bit for bit over diameters and bonds.
void expect_same_thresholds(const entrain::Scheme& a, const entrain::Scheme& b, int m) {
  for (double d : {1e-4, 2e-4, 6e-4})
    for (double f : {0.0, 2.0, 50.0})
      EXPECT_EQ(a.threshold(m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, f),
                b.threshold(m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, f)) << d << " " << f;
}

// The count kernel's means at u* = 0.6, u*t = 0.4 m/s, d = 200 um, 1e-4 m^2, 1e-6 s.
void expect_count_means(const entrain::Scheme& s, int m, double mean) {
  const double us = 0.6, ut = 0.4, d = 2e-4, area = 1e-4;
  std::vector<double> c(4), ex(4);
  entrain_batch b{4, 1, 0, 1, 0};
  ASSERT_EQ(entrain_sample_counts(s.get(), m, nullptr, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {&ut, 0, 0},
                                  {&area, 0, 0}, 1e-6, {c.data(), 1, 0}, {ex.data(), 1, 0}, nullptr, nullptr),
            ENTRAIN_OK);
  for (double x : ex) EXPECT_NEAR(x, mean, 1e-12);
}

TEST(Forms, ReferenceHeightOfAVersion1FileIsOneDiameter) {
  const entrain::Scheme s = entrain::Scheme::load_file(kVersion1Path);
  for (int m = 0; m < s.material_count(); ++m) EXPECT_EQ(s.launch_reference_height_d(m), 1.0);
  double h = -1.0;
  entrain_error e{};
  EXPECT_EQ(entrain_scheme_launch_reference_height(s.get(), 2, &h, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("material index 2"), std::string::npos) << e.message;
  EXPECT_EQ(entrain_scheme_launch_reference_height(s.get(), 0, nullptr, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_scheme_launch_reference_height(nullptr, 0, &h, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_THROW(s.launch_reference_height_d(5), entrain::Error);
}

TEST(Forms, Version2FileLoadsEveryForm) {
  Loaded l(slurp(kFormsPath));
  ASSERT_EQ(l.st, ENTRAIN_OK) << l.e.message << " at " << l.e.json_pointer;
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(l.s, l.material("all-new"), &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.threshold_form, 1);
  EXPECT_EQ(p.threshold_c_phi, 0.9);
  EXPECT_EQ(p.threshold_n_phi, 0.5);
  EXPECT_EQ(p.rate_form, 1);
  EXPECT_EQ(p.rate_m, 2.0);
  EXPECT_EQ(p.speed_shape, 1);
  EXPECT_EQ(p.speed_weibull_k, 3.5);
  EXPECT_EQ(p.speed_median_a_m_s, 0.1);
  EXPECT_EQ(p.speed_median_b, 0.25);
  EXPECT_EQ(p.alpha_shape, 1);
  EXPECT_DOUBLE_EQ(p.alpha_weibull_scale_rad, 15.0 * kDeg);
  EXPECT_EQ(p.alpha_weibull_k, 1.4);
  EXPECT_EQ(p.launch_reference_height_d, 1.5);
  entrain_fit_info fi{};
  ASSERT_EQ(entrain_scheme_fit_info(l.s, l.material("all-new"), "/threshold/c_phi", &fi, nullptr), ENTRAIN_OK);
  EXPECT_EQ(fi.ci95_lo, 0.5);
  EXPECT_EQ(fi.n, 8);
  double h = 0.0;
  ASSERT_EQ(entrain_scheme_launch_reference_height(l.s, l.material("weibull-speed"), &h, nullptr), ENTRAIN_OK);
  EXPECT_EQ(h, 0.0);
  ASSERT_EQ(entrain_scheme_launch_reference_height(l.s, l.material("seed-forms"), &h, nullptr), ENTRAIN_OK);
  EXPECT_EQ(h, 1.0);  // field absent: the seed's 1 d
  // A Weibull speed given by its mean: median = mean (ln 2)^(1/k) / Gamma(1 + 1/k); k = 2 by hand
  // (Python): sqrt(ln 2) / Gamma(1.5) = 0.9394372786996512.
  ASSERT_EQ(entrain_scheme_material_params(l.s, l.material("weibull-mean"), &p, nullptr), ENTRAIN_OK);
  EXPECT_NEAR(p.speed_median_a_m_s, 0.1 * 0.9394372786996512, 1e-16);
  EXPECT_NEAR(p.speed_median_b, 0.25 * 0.9394372786996512, 1e-16);
  // The later forms, in a file of their own (also a fuzzing seed).
  Loaded t(slurp(ENTRAIN_TEST_DATA_DIR "/forms-v2-table.json"));
  ASSERT_EQ(t.st, ENTRAIN_OK) << t.e.message << " at " << t.e.json_pointer;
  ASSERT_EQ(entrain_scheme_material_params(t.s, t.material("table-and-powers"), &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.threshold_form, 3);
  EXPECT_EQ(p.threshold_p_d0, 0.35);
  EXPECT_EQ(p.rate_form, 3);
  ASSERT_EQ(entrain_scheme_fit_info(t.s, t.material("table-and-powers"), "/rate/nodes/0/exponent", &fi, nullptr), ENTRAIN_OK);
  EXPECT_EQ(fi.ci95_hi, 6.86);
}

TEST(Forms, FormNamesAndVersionAsTheFilesSpellThem) {
  // The default scheme is version 2 (it states the seed's domain), spelt with the seed's forms; a
  // version 1 file's laws are the seed's forms under the same names.
  EXPECT_EQ(entrain::Scheme::load_default().format_version(), 2);
  EXPECT_EQ(entrain::Scheme::load_file(kVersion1Path).format_version(), 1);
  for (const entrain::Scheme& seed_forms : {entrain::Scheme::load_default(), entrain::Scheme::load_file(kVersion1Path)})
    for (int m = 0; m < seed_forms.material_count(); ++m) {
      EXPECT_EQ(seed_forms.form(m, "threshold"), "jia-wang-eq12");
      EXPECT_EQ(seed_forms.form(m, "rate"), "shao-2008-eq13");
      EXPECT_EQ(seed_forms.form(m, "cohesion"), "F_phi_over_d");
      EXPECT_EQ(seed_forms.form(m, "takeoff_speed"), "lognormal");
      EXPECT_EQ(seed_forms.form(m, "takeoff_angle_alpha"), "lognormal");
    }
  const entrain::Scheme v2 = entrain::Scheme::load_file(kFormsPath);
  EXPECT_EQ(v2.format_version(), 2);
  const int all_new = v2.material("all-new"), seed = v2.material("seed-forms");
  EXPECT_EQ(v2.form(all_new, "threshold"), "eq12-cohesion-power");
  EXPECT_EQ(v2.form(all_new, "rate"), "eq13-ratio-power");
  EXPECT_EQ(v2.form(all_new, "takeoff_speed"), "weibull");
  EXPECT_EQ(v2.form(all_new, "takeoff_angle_alpha"), "weibull");
  EXPECT_EQ(v2.form(seed, "threshold"), "jia-wang-eq12");
  EXPECT_EQ(v2.form(v2.material("weibull-alpha"), "takeoff_speed"), "lognormal");
  const entrain::Scheme t = entrain::Scheme::load_file(ENTRAIN_TEST_DATA_DIR "/forms-v2-table.json");
  EXPECT_EQ(t.form(0, "threshold"), "eq12-diameter-powers");
  EXPECT_EQ(t.form(0, "rate"), "power-table");
  const entrain::Scheme g = entrain::Scheme::load_buffer(
      forms_with("\"rule\": \"F_phi_over_d\",\n    \"default_F_phi_over_weight\": 2.0",
                 "\"rule\": \"gamma_constant\", \"gamma_N_m\": 3e-4"));
  EXPECT_EQ(g.form(0, "cohesion"), "gamma_constant");
  EXPECT_EQ(entrain_scheme_format_version(nullptr), 0);
}

TEST(Forms, FormQueryErrorsNameTheArgument) {
  const entrain::Scheme s = entrain::Scheme::load_default();
  const char* name = "unchanged";
  entrain_error e{};
  EXPECT_EQ(entrain_scheme_material_form(s.get(), 0, "speed", &name, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("'speed' is not one of threshold, rate, cohesion, takeoff_speed"),
            std::string::npos) << e.message;
  EXPECT_STREQ(name, "unchanged");
  EXPECT_EQ(entrain_scheme_material_form(s.get(), 2, "rate", &name, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_scheme_material_form(s.get(), 0, nullptr, &name, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_scheme_material_form(s.get(), 0, "rate", nullptr, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_scheme_material_form(nullptr, 0, "rate", &name, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_THROW(s.form(0, "beta"), entrain::Error);
}

TEST(Forms, FitFieldsListEveryFittedValueOnce) {
  Loaded l(slurp(kFormsPath));
  ASSERT_EQ(l.st, ENTRAIN_OK) << l.e.message;
  const int m = l.material("all-new");
  const int n = entrain_scheme_fit_count(l.s, m);
  ASSERT_GT(n, 0);
  std::vector<std::string> fields;
  for (int i = 0; i < n; ++i) {
    const char* f = entrain_scheme_fit_field(l.s, m, i);
    ASSERT_NE(f, nullptr) << i;
    entrain_fit_info fi{};
    EXPECT_EQ(entrain_scheme_fit_info(l.s, m, f, &fi, nullptr), ENTRAIN_OK) << f;
    fields.emplace_back(f);
  }
  EXPECT_TRUE(std::is_sorted(fields.begin(), fields.end()));
  EXPECT_EQ(std::adjacent_find(fields.begin(), fields.end()), fields.end());
  EXPECT_NE(std::find(fields.begin(), fields.end(), "/threshold/c_phi"), fields.end());
  EXPECT_EQ(entrain_scheme_fit_field(l.s, m, n), nullptr);
  EXPECT_EQ(entrain_scheme_fit_field(l.s, m, -1), nullptr);
  EXPECT_EQ(entrain_scheme_fit_field(l.s, 99, 0), nullptr);
  EXPECT_EQ(entrain_scheme_fit_count(l.s, 99), 0);
  EXPECT_EQ(entrain_scheme_fit_count(nullptr, 0), 0);
  const entrain::Scheme s = entrain::Scheme::load_file(kFormsPath);
  EXPECT_EQ(s.fit_fields(m), fields);
  EXPECT_EQ(s.fit_info(m, "/threshold/c_phi").n, 8);
  EXPECT_THROW(s.fit_fields(99), entrain::Error);
}

// eq12-cohesion-power: u*t = A_N sqrt(((rho_p - rho_f)/rho_f) g d (1 + c_phi (F_phi/G)^n_phi)).
TEST(Forms, CohesionPowerThresholdMatchesHandValues) {
  const entrain::Scheme s = entrain::Scheme::load_file(kFormsPath);
  const int m = s.material("all-new");
  // By hand (Python): A_N = 0.2, c_phi = 0.9, n_phi = 0.5, default F_phi = 2 G, d = 200 um.
  EXPECT_NEAR(s.threshold(m, 2e-4), 0.620715209457339, 1e-14);
  EXPECT_NEAR(s.threshold(m, 2e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 0.0), 0.4117300086221552, 1e-14);
  // The same cohesion given as F_phi in newtons and as gamma = F_phi / d.
  const double G = 2650.0 * (entrain::common::kPi / 6.0) * 2e-4 * 2e-4 * 2e-4 * 9.8;
  EXPECT_NEAR(s.threshold(m, 2e-4, ENTRAIN_COHESION_F_PHI_N, 2.0 * G), 0.620715209457339, 1e-14);
  EXPECT_NEAR(s.threshold(m, 2e-4, ENTRAIN_COHESION_GAMMA_N_M, 2.0 * G / 2e-4), 0.620715209457339, 1e-14);
}

// eq12-diameter-power: eq12-cohesion-power times (d / 1 mm)^p_d; p_d = 0 is the cohesion power
// bit for bit, and p_d is read with its range.
TEST(Forms, DiameterPowerThresholdMatchesHandValues) {
  auto with_p = [](const std::string& p_d) { return threshold_form_with("eq12-diameter-power", ", \"p_d\": " + p_d); };
  const entrain::Scheme s = entrain::Scheme::load_buffer(with_p("0.5"));
  const int m = s.material("all-new");
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(s.get(), m, &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.threshold_form, 2);
  EXPECT_EQ(p.threshold_p_d, 0.5);
  // By hand (Python): the cohesion power's values times (2e-4 / 1e-3)**0.5.
  EXPECT_NEAR(s.threshold(m, 2e-4), 0.27759228060292607, 1e-14);
  EXPECT_NEAR(s.threshold(m, 2e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 0.0), 0.1841312575311427, 1e-14);
  expect_same_thresholds(entrain::Scheme::load_buffer(with_p("0.0")), entrain::Scheme::load_file(kFormsPath), m);
  Loaded bad(with_p("4"));
  EXPECT_EQ(bad.st, ENTRAIN_ERR_OUT_OF_RANGE);
  EXPECT_EQ(std::string(bad.e.json_pointer), "/materials/all-new/threshold/p_d");
  EXPECT_NE(std::string(bad.e.message).find("3"), std::string::npos) << bad.e.message;
  Loaded missing(forms_with("\"form\": \"eq12-cohesion-power\"", "\"form\": \"eq12-diameter-power\""));
  EXPECT_NE(missing.st, ENTRAIN_OK);
  EXPECT_NE(std::string(missing.e.message).find("p_d"), std::string::npos) << missing.e.message;
}

// eq12-diameter-powers: the diameter power with the cohesionless 1 in the root replaced by
// (d / 1 mm)^(2 p_d0); p_d0 = 0 is eq12-diameter-power bit for bit.
TEST(Forms, DiameterPowersThresholdMatchesHandValues) {
  auto with_p = [](const std::string& form, const std::string& extra) {
    return threshold_form_with(form, ", \"p_d\": 0.5" + extra);
  };
  const entrain::Scheme s = entrain::Scheme::load_buffer(with_p("eq12-diameter-powers", ", \"p_d0\": 0.25"));
  const int m = s.material("all-new");
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(s.get(), m, &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.threshold_form, 3);
  EXPECT_EQ(p.threshold_p_d0, 0.25);
  // By hand (Python): 0.2 sqrt(B (0.2**0.5 + 0.9 F**0.5)) 0.2**0.5, B = (2650 - 1.225) / 1.225 9.8 2e-4,
  // at the scheme's default F = 2 G and at F = 0.
  EXPECT_NEAR(s.threshold(m, 2e-4), 0.2414862876034885, 1e-14);
  EXPECT_NEAR(s.threshold(m, 2e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 0.0), 0.12313599331706848, 1e-14);
  expect_same_thresholds(entrain::Scheme::load_buffer(with_p("eq12-diameter-powers", ", \"p_d0\": 0.0")),
                         entrain::Scheme::load_buffer(with_p("eq12-diameter-power", "")), m);
  Loaded bad(with_p("eq12-diameter-powers", ", \"p_d0\": 3.5"));
  EXPECT_EQ(bad.st, ENTRAIN_ERR_OUT_OF_RANGE);
  EXPECT_EQ(std::string(bad.e.json_pointer), "/materials/all-new/threshold/p_d0");
  EXPECT_NE(std::string(bad.e.message).find("[-2, 3]"), std::string::npos) << bad.e.message;
  Loaded missing(with_p("eq12-diameter-powers", ""));
  EXPECT_EQ(missing.st, ENTRAIN_ERR_MISSING_FIELD);
  EXPECT_NE(std::string(missing.e.message).find("p_d0"), std::string::npos) << missing.e.message;
  Loaded stray(with_p("eq12-diameter-power", ", \"p_d0\": 0.1"));
  EXPECT_EQ(stray.st, ENTRAIN_ERR_UNKNOWN_FIELD);
}

// With c_phi = (pi/6) rho_p / (rho_p - rho_f) and n_phi = 1 the generalised form is Eq. 12.
TEST(Forms, CohesionPowerReducesToEq12) {
  const double c_phi = (entrain::common::kPi / 6.0) * 2650.0 / (2650.0 - 1.225);
  char buf[64];
  std::snprintf(buf, sizeof buf, "\"value\": %.17g,", c_phi);
  std::string text = forms_with("\"value\": 0.9,", buf);
  const auto pos = text.find("\"n_phi\": 0.5");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 12, "\"n_phi\": 1.0");
  const entrain::Scheme gen = entrain::Scheme::load_buffer(text);
  const entrain::Scheme seed = entrain::Scheme::load_default();
  // seed sand: A_N = 0.111; the generalised form at A_N 0.2: compare ratios.
  for (double d : {1e-4, 2e-4, 5e-4})
    for (double f : {0.0, 2.0, 10.0, 50.0}) {
      const double a = gen.threshold(gen.material("all-new"), d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, f) / 0.2;
      const double b = seed.threshold(seed.material("sand"), d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, f) / 0.111;
      EXPECT_NEAR(a / b, 1.0, 1e-15) << d << " " << f;
    }
}

// eq13-ratio-power: N_e = xi u* (1 - u*t^2/u*^2) (u*/u*t)^m d^-3.
TEST(Forms, RatioPowerRateMatchesHandValues) {
  const entrain::Scheme s = entrain::Scheme::load_file(kFormsPath);
  const int m = s.material("all-new");
  // By hand: xi = 0.005, m = 2, u* = 0.6, u*t = 0.4, d = 200 um: 4.6875e8.
  EXPECT_NEAR(s.rate(m, 2e-4, 0.6, 0.4), 4.6875e8, 4.6875e8 * 1e-14);
  EXPECT_EQ(s.rate(m, 2e-4, 0.4, 0.4), 0.0);
  EXPECT_EQ(s.rate(m, 2e-4, 0.3, 0.4), 0.0);
  EXPECT_NEAR(s.expected_count(m, 2e-4, 0.6, 0.4, 1e-4, 1e-3), 4.6875e8 * 1e-7, 1e-5);
  entrain_error e{};
  double r = 0.0;
  EXPECT_EQ(entrain_rate(s.get(), m, 2e-4, 0.6, 0.0, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("eq13-ratio-power"), std::string::npos) << e.message;
  // The count kernel uses the same law.
  expect_count_means(s, m, 4.6875e8 * 1e-10);
}

// eq13-threshold-power: eq13-ratio-power times (u*t / sqrt(g d))^q; q = 0 is the ratio form bit
// for bit, and q is read with its range.
TEST(Forms, ThresholdPowerRateMatchesHandValues) {
  const std::string ratio = "\"form\": \"eq13-ratio-power\",\n    \"xi\": 0.005,\n    \"m\": 2.0";
  auto with_q = [&](const std::string& q) {
    return forms_with(ratio, "\"form\": \"eq13-threshold-power\", \"xi\": 0.005, \"m\": 2.0, \"q\": " + q);
  };
  const entrain::Scheme s = entrain::Scheme::load_buffer(with_q("0.5"));
  const int m = s.material("all-new");
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(s.get(), m, &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.rate_form, 2);
  EXPECT_EQ(p.rate_q, 0.5);
  // By hand (Python): 4.6875e8 * (0.4 / sqrt(9.8 * 2e-4))**0.5 = 1408987883.8973548.
  EXPECT_NEAR(s.rate(m, 2e-4, 0.6, 0.4), 1408987883.8973548, 1408987883.8973548 * 1e-14);
  EXPECT_EQ(s.rate(m, 2e-4, 0.4, 0.4), 0.0);
  EXPECT_NEAR(s.expected_count(m, 2e-4, 0.6, 0.4, 1e-4, 1e-3), 1408987883.8973548 * 1e-7, 1e-4);
  entrain_error e{};
  double r = 0.0;
  EXPECT_EQ(entrain_rate(s.get(), m, 2e-4, 0.6, 0.0, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("eq13-threshold-power"), std::string::npos) << e.message;
  // The count kernel uses the same law.
  expect_count_means(s, m, 1408987883.8973548 * 1e-10);
  const entrain::Scheme zero = entrain::Scheme::load_buffer(with_q("0.0"));
  const entrain::Scheme one = entrain::Scheme::load_file(kFormsPath);
  for (double u : {0.41, 0.6, 2.0}) EXPECT_EQ(zero.rate(m, 2e-4, u, 0.4), one.rate(m, 2e-4, u, 0.4)) << u;
  Loaded bad(with_q("11"));
  EXPECT_EQ(bad.st, ENTRAIN_ERR_OUT_OF_RANGE);
  EXPECT_NE(std::string(bad.e.message).find("q"), std::string::npos) << bad.e.message;
  EXPECT_NE(std::string(bad.e.message).find("10"), std::string::npos) << bad.e.message;
  EXPECT_EQ(std::string(bad.e.json_pointer), "/materials/all-new/rate/q");
  Loaded missing(forms_with(ratio, "\"form\": \"eq13-threshold-power\", \"xi\": 0.005, \"m\": 2.0"));
  EXPECT_NE(missing.st, ENTRAIN_OK);
  EXPECT_NE(std::string(missing.e.json_pointer).find("/materials/all-new/rate"), std::string::npos) << missing.e.json_pointer;
}

// A table's nodes that its loader refuses: the status, the pointer and words of the message.
struct Refusal {
  std::string nodes, pointer, says;
  entrain_status st;
};

// Each case's nodes, in the file `with_nodes` makes of them, are refused as the case says.
void expect_refusals(std::string (*with_nodes)(const std::string&), const std::vector<Refusal>& cases) {
  for (const Refusal& c : cases) {
    Loaded bad(with_nodes(c.nodes));
    EXPECT_EQ(bad.st, c.st) << c.nodes << ": " << bad.e.message;
    EXPECT_EQ(std::string(bad.e.json_pointer), c.pointer) << bad.e.message;
    EXPECT_NE(std::string(bad.e.message).find(c.says), std::string::npos) << bad.e.message;
  }
}

// The power table: two diameters with two levels each. At a node it is the node's own power law;
// between nodes lambda = ln(N_t d^2 sqrt(d/g)) and b are linear in ln T, then in ln d; beyond
// them the end pair extrapolates. Hand values from the nodes below (g = 9.8).
std::string power_table(const std::string& nodes) {
  const std::string ratio = "\"form\": \"eq13-ratio-power\",\n    \"xi\": 0.005,\n    \"m\": 2.0";
  return forms_with(ratio, "\"form\": \"power-table\", \"nodes\": [" + nodes + "]");
}
const std::string kTableNodes =
    "{\"d_m\": 4e-4, \"threshold_over_sqrt_gd\": 20, \"rate_at_threshold_per_m2_s\": 4e7, \"exponent\": 2.0},"
    "{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 4.0},"
    "{\"d_m\": 4e-4, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 5e5, \"exponent\": 4.5},"
    "{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 20, "
    "\"rate_at_threshold_per_m2_s\": {\"value\": 1e8, \"ci95\": [9e7, 1.1e8], \"n\": 15}, \"exponent\": 1.5}";

TEST(Forms, PowerTableRateMatchesHandValues) {
  const entrain::Scheme s = entrain::Scheme::load_buffer(power_table(kTableNodes));
  const int m = s.material("all-new");
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(s.get(), m, &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.rate_form, 3);
  EXPECT_TRUE(std::isnan(p.xi));
  auto ut = [](double d, double T) { return T * std::sqrt(9.8 * d); };
  auto near = [](double a, double b) { EXPECT_NEAR(a, b, 1e-12 * b) << a << " vs " << b; };
  // At a node (nodes given in any order): 1e6 * 1.5^4.
  near(s.rate(m, 2e-4, 1.5 * ut(2e-4, 5), ut(2e-4, 5)), 1e6 * std::pow(1.5, 4.0));
  near(s.rate(m, 4e-4, 1.5 * ut(4e-4, 20), ut(4e-4, 20)), 4e7 * std::pow(1.5, 2.0));
  // Between the levels at 200 um, T = 10 (halfway in ln T): N_t = 1e7, b = 2.75.
  near(s.rate(m, 2e-4, 2.0 * ut(2e-4, 10), ut(2e-4, 10)), 1e7 * std::pow(2.0, 2.75));
  // Between the diameters at T = 5, d = sqrt(2e-4 * 4e-4) (halfway in ln d): the d-scaling of
  // lambda cancels, N_t = sqrt(1e6 * 5e5), b = 4.25.
  const double dm = std::sqrt(2e-4 * 4e-4);
  near(s.rate(m, dm, 1.25 * ut(dm, 5), ut(dm, 5)), std::sqrt(5e11) * std::pow(1.25, 4.25));
  // Beyond the levels, T = 40 at 200 um (1.5 times the span in ln T): N_t = 1e9, b = 0.25.
  near(s.rate(m, 2e-4, 1.6 * ut(2e-4, 40), ut(2e-4, 40)), 1e9 * std::pow(1.6, 0.25));
  EXPECT_EQ(s.rate(m, 2e-4, ut(2e-4, 5), ut(2e-4, 5)), 0.0);  // zero at the threshold
  entrain_error e{};
  double r = 0.0;
  EXPECT_EQ(entrain_rate(s.get(), m, 2e-4, 0.6, 0.0, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("power-table"), std::string::npos) << e.message;
  // The count kernel uses the same law: at u* = 0.6, u*t = 0.4, d = 200 um (T = 9.035).
  expect_count_means(s, m, s.rate(m, 2e-4, 0.6, 0.4) * 1e-10);
  // A node's fitted value keeps its interval, under its pointer.
  entrain_fit_info fi{};
  ASSERT_EQ(entrain_scheme_fit_info(s.get(), m, "/rate/nodes/3/rate_at_threshold_per_m2_s", &fi, nullptr), ENTRAIN_OK);
  EXPECT_EQ(fi.ci95_hi, 1.1e8);
  EXPECT_EQ(fi.n, 15);
  // One node is a power law everywhere.
  const entrain::Scheme one = entrain::Scheme::load_buffer(power_table(
      "{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 4.0}"));
  near(one.rate(m, 3e-4, 0.9, 0.6), 1e6 * std::pow(1.5, 4.0) * std::pow(2e-4 / 3e-4, 2.5));
}

TEST(Forms, PowerTableRefusesBadNodes) {
  const std::string node = "{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 4.0}";
  const std::vector<Refusal> cases = {
      {"", "/materials/all-new/rate/nodes", "1 to 4096", ENTRAIN_ERR_OUT_OF_RANGE},
      {node + "," + node, "/materials/all-new/rate/nodes/1", "same diameter and threshold", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 11}",
       "/materials/all-new/rate/nodes/0/exponent", "10", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 0.5, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 4}",
       "/materials/all-new/rate/nodes/0/d_m", "diameter", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 0, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 4}",
       "/materials/all-new/rate/nodes/0/threshold_over_sqrt_gd", "threshold", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 5, \"exponent\": 4}",
       "/materials/all-new/rate/nodes/0/rate_at_threshold_per_m2_s", "rate at the threshold", ENTRAIN_ERR_MISSING_FIELD},
      {"{\"d_m\": 2e-4, \"threshold_over_sqrt_gd\": 5, \"rate_at_threshold_per_m2_s\": 1e6, \"exponent\": 4, \"xi\": 1}",
       "/materials/all-new/rate/nodes/0/xi", "", ENTRAIN_ERR_UNKNOWN_FIELD},
  };
  expect_refusals(power_table, cases);
}

// The threshold table: two diameters, three and two bond levels. ln A = ln(u*t / sqrt(B)), B =
// ((rho_p - rho_f)/rho_f) g d, is linear in ln(1 + F) along a diameter's nodes, then in ln d;
// beyond them the end pair extrapolates. Hand values (Python) from the nodes below (sand in air,
// g = 9.8), given in no order.
std::string threshold_table(const std::string& nodes) {
  std::string t = slurp(kFormsPath);
  const auto from = t.find("\"form\": \"eq12-cohesion-power\"");
  const auto to = t.find("\"n_phi\": 0.5", from);
  EXPECT_NE(to, std::string::npos);
  if (to != std::string::npos) t.replace(from, to + 12 - from, "\"form\": \"threshold-table\", \"nodes\": [" + nodes + "]");
  return t;
}
const std::string kThresholdNodes =
    "{\"d_m\": 4e-4, \"F_phi_over_weight\": 10, \"u_star_t_m_s\": 1.2},"
    "{\"d_m\": 2e-4, \"F_phi_over_weight\": 2, \"u_star_t_m_s\": 0.4},"
    "{\"d_m\": 2e-4, \"F_phi_over_weight\": 0, \"u_star_t_m_s\": 0.2},"
    "{\"d_m\": 4e-4, \"F_phi_over_weight\": 0, \"u_star_t_m_s\": 0.35},"
    "{\"d_m\": 2e-4, \"F_phi_over_weight\": 10, \"u_star_t_m_s\": {\"value\": 0.8, \"ci95\": [0.7, 0.9], \"n\": 4}}";

TEST(Forms, ThresholdTableMatchesHandValues) {
  const entrain::Scheme s = entrain::Scheme::load_buffer(threshold_table(kThresholdNodes));
  const int m = s.material("all-new");
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(s.get(), m, &p, nullptr), ENTRAIN_OK);
  EXPECT_EQ(p.threshold_form, 4);
  EXPECT_TRUE(std::isnan(p.A_N_sqrt) && std::isnan(p.threshold_c_phi) && std::isnan(p.threshold_p_d));
  EXPECT_EQ(s.form(m, "threshold"), "threshold-table");
  auto at = [&](double d, double F) { return s.threshold(m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F); };
  auto near = [](double a, double b) { EXPECT_NEAR(a, b, 1e-14 * b) << a << " vs " << b; };
  // At the nodes, and at the material's default bond (2 G), also given in newtons.
  near(at(2e-4, 2.0), 0.4);
  near(at(4e-4, 10.0), 1.2);
  near(s.threshold(m, 2e-4), 0.4);
  const double G = 2650.0 * (entrain::common::kPi / 6.0) * 2e-4 * 2e-4 * 2e-4 * 9.8;
  near(s.threshold(m, 2e-4, ENTRAIN_COHESION_F_PHI_N, 2.0 * G), 0.4);
  // Between the bonds at 200 um (F = 5) and at 400 um (F = 2, between its 0 and 10 G).
  near(at(2e-4, 5.0), 0.5789683094062164);
  near(at(4e-4, 2.0), 0.6155082173154978);
  // Between the diameters halfway in ln d: sqrt(B) carries d, so u*t is the nodes' geometric mean.
  near(at(std::sqrt(2e-4 * 4e-4), 0.0), std::sqrt(0.2 * 0.35));
  // Beyond the nodes: 50 G at 200 um, and 800 um (0.35^2 / 0.2) without a bond.
  near(at(2e-4, 50.0), 1.8133651892408966);
  near(at(8e-4, 0.0), 0.35 * 0.35 / 0.2);
  // Far beyond the last diameter (12.8 mm, six times the span in ln d) the two diameters' lines
  // in F continued apart would fall from 5.745 m/s at 0 G to 5.466 at 1 G and 5.310 at 2 G: the
  // threshold is held at the weaker bond's instead, and rises again where the lines do (10 G:
  // 1.2^6 / 0.8^5 = 9.1125).
  near(at(1.28e-2, 0.0), std::pow(0.35, 6) / std::pow(0.2, 5));
  EXPECT_EQ(at(1.28e-2, 1.0), at(1.28e-2, 0.0));
  EXPECT_EQ(at(1.28e-2, 2.0), at(1.28e-2, 0.0));
  near(at(1.28e-2, 10.0), std::pow(1.2, 6) / std::pow(0.8, 5));
  // A host's own air density enters through B, as in every Eq. 12 form.
  entrain_constants c = p.constants;
  c.air_density_kg_m3 = 1.0;
  near(s.threshold(m, 2e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 2.0, &c), 0.4 * 1.1068441884637743);
  // The count kernel's own threshold (no u*t view) is the table's: 400 um at 2 G.
  const double us = 1.0, d = 4e-4, area = 1e-4;
  double count = 0.0, expected = 0.0;
  entrain_batch b{1, 1, 0, 1, 0};
  ASSERT_EQ(entrain_sample_counts(s.get(), m, nullptr, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {nullptr, 0, 0},
                                  {&area, 0, 0}, 1e-6, {&count, 1, 0}, {&expected, 1, 0}, nullptr, nullptr),
            ENTRAIN_OK);
  near(expected, s.expected_count(m, d, us, 0.6155082173154978, area, 1e-6));
  // A node's fitted value keeps its interval, under its pointer.
  const entrain_fit_info fi = s.fit_info(m, "/threshold/nodes/4/u_star_t_m_s");
  EXPECT_EQ(fi.ci95_lo, 0.7);
  EXPECT_EQ(fi.n, 4);
  // One node is Eq. 12's cohesionless scaling everywhere: u*t grows as sqrt(d).
  const entrain::Scheme one =
      entrain::Scheme::load_buffer(threshold_table("{\"d_m\": 2e-4, \"F_phi_over_weight\": 0, \"u_star_t_m_s\": 0.2}"));
  near(one.threshold(m, 8e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 10.0), 0.4);
}

TEST(Forms, ThresholdTableRefusesBadNodes) {
  const std::string node = "{\"d_m\": 2e-4, \"F_phi_over_weight\": 2, \"u_star_t_m_s\": 0.4}";
  const std::vector<Refusal> cases = {
      {"", "/materials/all-new/threshold/nodes", "1 to 4096", ENTRAIN_ERR_OUT_OF_RANGE},
      {node + "," + node, "/materials/all-new/threshold/nodes/1", "same diameter and F_phi_over_weight",
       ENTRAIN_ERR_OUT_OF_RANGE},
      {node + ",{\"d_m\": 2e-4, \"F_phi_over_weight\": 10, \"u_star_t_m_s\": 0.3}",
       "/materials/all-new/threshold/nodes/1", "must not fall as F_phi_over_weight grows", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 2e-4, \"F_phi_over_weight\": -1, \"u_star_t_m_s\": 0.4}",
       "/materials/all-new/threshold/nodes/0/F_phi_over_weight", "[0, 1000]", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 2e-4, \"F_phi_over_weight\": 2, \"u_star_t_m_s\": 0}",
       "/materials/all-new/threshold/nodes/0/u_star_t_m_s", "threshold", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 0.5, \"F_phi_over_weight\": 2, \"u_star_t_m_s\": 0.4}",
       "/materials/all-new/threshold/nodes/0/d_m", "diameter", ENTRAIN_ERR_OUT_OF_RANGE},
      {"{\"d_m\": 2e-4, \"F_phi_over_weight\": 2}",
       "/materials/all-new/threshold/nodes/0/u_star_t_m_s", "threshold", ENTRAIN_ERR_MISSING_FIELD},
      {"{\"d_m\": 2e-4, \"F_phi_over_weight\": 2, \"u_star_t_m_s\": 0.4, \"A_N\": 0.1}",
       "/materials/all-new/threshold/nodes/0/A_N", "", ENTRAIN_ERR_UNKNOWN_FIELD},
  };
  expect_refusals(threshold_table, cases);
  // The form's fields are its nodes alone.
  std::string stray = threshold_table(node);
  stray.replace(stray.find("\"nodes\""), 7, "\"A_N\": 0.1, \"nodes\"");
  Loaded with_A_N(stray);
  EXPECT_EQ(with_A_N.st, ENTRAIN_ERR_UNKNOWN_FIELD) << with_A_N.e.message;
  EXPECT_EQ(std::string(with_A_N.e.json_pointer), "/materials/all-new/threshold/A_N");
}

// A version 2 file naming the seed's forms samples exactly what the version 1 file does.
TEST(Forms, SeedFormsInVersion2GiveVersion1Bits) {
  const entrain::Scheme v2 = entrain::Scheme::load_file(kFormsPath);
  std::string v1 = slurp(kFormsPath);
  // The "seed-forms" material in version 1 spelling, alone.
  Loaded l(v1);
  ASSERT_EQ(l.st, ENTRAIN_OK);
  entrain_material_params p2{};
  ASSERT_EQ(entrain_scheme_material_params(l.s, l.material("seed-forms"), &p2, nullptr), ENTRAIN_OK);
  const std::string text1 = R"({"format": "entrain-scheme", "version": 1, "name": "v1",
    "provenance": {"producer": "test", "date": "2000-01-01"},
    "materials": {"sand": {
      "constants": {"particle_density_kg_m3": 2650.0, "air_density_kg_m3": 1.225, "gravity_m_s2": 9.8,
                    "air_kinematic_viscosity_m2_s": 1.5e-5},
      "threshold": {"law": "shao_lu_2000", "A_N": {"form": "squared", "value": 0.0123}},
      "cohesion": {"rule": "F_phi_over_d", "default_F_phi_over_weight": 2.0},
      "rate": {"law": "shao_2008", "xi": 0.01},
      "takeoff_speed": {"distribution": "lognormal", "location": {"statistic": "median", "a_m_s": 0.1, "b": 0.25},
                        "spread": {"rule": "constant_sigma_ln", "sigma_ln": 0.26}},
      "takeoff_angle_alpha": {"distribution": "lognormal", "parameterization": "median_sigma_ln",
                              "median_deg": 12.0, "sigma_ln": 0.8},
      "lateral_angle_beta": {"distribution": "normal", "mean_deg": 0.0, "std_deg": 7.0}}}})";
  const entrain::Scheme s1 = entrain::Scheme::load_buffer(text1);
  EXPECT_EQ(s1.threshold(0, 2e-4), v2.threshold(v2.material("seed-forms"), 2e-4));
  EXPECT_EQ(s1.rate(0, 2e-4, 0.5, 0.3), v2.rate(v2.material("seed-forms"), 2e-4, 0.5, 0.3));
  for (bool fast : {false, true}) {
    const size_t n = 777;
    std::vector<double> us(n), a(3 * n), b(3 * n);
    for (size_t i = 0; i < n; ++i) us[i] = 0.2 + 0.001 * double(i);
    const double d = 2e-4;
    entrain::Options o;
    o.fast(fast);
    const entrain_batch bt{n, 1, 5, 1, 0};
    s1.sample_launch(0, &o, 9, 3, bt, {us.data(), 1, 0}, {&d, 0, 0}, {a.data(), 1, 0}, {a.data() + n, 1, 0},
                     {a.data() + 2 * n, 1, 0});
    v2.sample_launch(v2.material("seed-forms"), &o, 9, 3, bt, {us.data(), 1, 0}, {&d, 0, 0}, {b.data(), 1, 0},
                     {b.data() + n, 1, 0}, {b.data() + 2 * n, 1, 0});
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << fast;
  }
}

struct Sample {
  std::vector<double> speed, alpha, beta;
};

// n launch vectors of one material at one u*, as speed, alpha = atan2(w, u), beta = atan(v/u).
Sample launch(const entrain::Scheme& s, int m, bool fast, size_t n, double u_star, size_t chunk = 0) {
  std::vector<double> u(n), v(n), w(n);
  const double d = 2e-4;
  entrain::Options o;
  o.fast(fast);
  if (chunk == 0) chunk = n;
  for (size_t lo = 0; lo < n; lo += chunk) {
    const size_t k = std::min(chunk, n - lo);
    const entrain_batch b{k, 1, lo, 1, 0};
    s.sample_launch(m, &o, 42, 7, b, {&u_star, 0, 0}, {&d, 0, 0}, {u.data() + lo, 1, 0}, {v.data() + lo, 1, 0},
                    {w.data() + lo, 1, 0});
  }
  Sample r;
  for (size_t i = 0; i < n; ++i) {
    r.speed.push_back(std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]));
    r.alpha.push_back(std::atan2(w[i], u[i]));
    r.beta.push_back(u[i] > 0.0 ? std::atan(v[i] / u[i]) : 0.0);
  }
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Forms, Version2LaunchIsReproducibleAndSplitInvariant) {
  const entrain::Scheme s = entrain::Scheme::load_file(kFormsPath);
  for (const char* name : {"all-new", "weibull-speed", "weibull-alpha"})
    for (bool fast : {false, true}) {
      const int m = s.material(name);
      const Sample a = launch(s, m, fast, 4099, 0.4);
      const Sample b = launch(s, m, fast, 4099, 0.4);
      EXPECT_TRUE(same_bits(a.speed, b.speed) && same_bits(a.alpha, b.alpha)) << name << fast;
      for (size_t chunk : {1u, 3u, 17u, 255u, 256u, 257u}) {
        const Sample c = launch(s, m, fast, 4099, 0.4, chunk);
        EXPECT_TRUE(same_bits(a.speed, c.speed) && same_bits(a.alpha, c.alpha) && same_bits(a.beta, c.beta))
            << name << " fast " << fast << " chunk " << chunk;
      }
    }
}

double mean_of(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / double(x.size());
}
double std_of(const std::vector<double>& x) {
  const double m = mean_of(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / double(x.size() - 1));
}
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double mx = mean_of(x), my = mean_of(y);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// Weibull with scale lambda and shape k: mean lambda Gamma(1 + 1/k), variance
// lambda^2 (Gamma(1 + 2/k) - Gamma(1 + 1/k)^2).
void expect_weibull_moments(const std::vector<double>& x, double scale, double k, const std::string& what) {
  const double g1 = std::tgamma(1.0 + 1.0 / k), g2 = std::tgamma(1.0 + 2.0 / k);
  const double mean = scale * g1, sd = scale * std::sqrt(g2 - g1 * g1);
  const double n = double(x.size());
  EXPECT_NEAR(mean_of(x), mean, 5.0 * sd / std::sqrt(n)) << what;
  EXPECT_NEAR(std_of(x), sd, 5.0 * sd * std::sqrt(2.0 / n) * 1.5) << what;
}

void expect_lognormal_moments(const std::vector<double>& x, double median, double s, const std::string& what) {
  const double mean = median * std::exp(0.5 * s * s), sd = mean * std::sqrt(std::expm1(s * s));
  const double n = double(x.size());
  EXPECT_NEAR(mean_of(x), mean, 5.0 * sd / std::sqrt(n)) << what;
  EXPECT_NEAR(std_of(x), sd, 5.0 * sd * std::sqrt(2.0 / n) * 2.0) << what;
}

// A lognormal alpha is clamped at 90 deg (0.6 % of draws at median 12 deg, sigma_ln 0.8), which
// moves its moments: its quartiles, below the clamp, are checked instead (5 standard errors).
void expect_lognormal_quartiles(std::vector<double> x, double median, double s, const std::string& what) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  for (double zq : {-0.6744897501960817, 0.0, 0.6744897501960817}) {
    const double p = 0.5 * std::erfc(-zq / std::sqrt(2.0));
    const double q = median * std::exp(s * zq);
    const double pdf = std::exp(-0.5 * zq * zq) / (q * s * std::sqrt(2.0 * entrain::common::kPi));
    const double se = std::sqrt(p * (1.0 - p) / n) / pdf;
    EXPECT_NEAR(x[size_t(p * n)], q, 5.0 * se) << what << " quantile " << p;
  }
}

TEST(Forms, Version2LaunchMomentsMatchTheForms) {
  const entrain::Scheme s = entrain::Scheme::load_file(kFormsPath);
  const double us = 0.4, median = 0.1 + 0.25 * us;
  const double k_speed = 3.5, speed_scale = median / std::pow(std::log(2.0), 1.0 / k_speed);
  const size_t n = 200000;
  for (bool fast : {false, true}) {
    const std::string tag = fast ? " fast" : " exact";
    const Sample ww = launch(s, s.material("all-new"), fast, n, us);
    expect_weibull_moments(ww.speed, speed_scale, k_speed, "all-new speed" + tag);
    expect_weibull_moments(ww.alpha, 15.0 * kDeg, 1.4, "all-new alpha" + tag);
    EXPECT_NEAR(mean_of(ww.beta), 0.0, 5.0 * 7.0 * kDeg / std::sqrt(double(n)));
    EXPECT_NEAR(std_of(ww.beta), 7.0 * kDeg, 0.02 * 7.0 * kDeg);
    const Sample wl = launch(s, s.material("weibull-speed"), fast, n, us);
    expect_weibull_moments(wl.speed, speed_scale, k_speed, "weibull-speed speed" + tag);
    expect_lognormal_quartiles(wl.alpha, 12.0 * kDeg, 0.8, "weibull-speed alpha" + tag);
    EXPECT_NEAR(std_of(wl.beta), 7.0 * kDeg, 0.02 * 7.0 * kDeg);
    const Sample lw = launch(s, s.material("weibull-alpha"), fast, n, us);
    expect_lognormal_moments(lw.speed, median, 0.26, "weibull-alpha speed" + tag);
    expect_weibull_moments(lw.alpha, 15.0 * kDeg, 1.4, "weibull-alpha alpha" + tag);
    EXPECT_NEAR(std_of(lw.beta), 7.0 * kDeg, 0.02 * 7.0 * kDeg);
    // Speed, alpha and beta come from separate uniforms: uncorrelated (5 sigma = 0.011).
    for (const Sample* x : {&ww, &wl, &lw}) {
      EXPECT_LT(std::fabs(correlation(x->speed, x->alpha)), 0.011) << tag;
      EXPECT_LT(std::fabs(correlation(x->speed, x->beta)), 0.011) << tag;
      EXPECT_LT(std::fabs(correlation(x->alpha, x->beta)), 0.011) << tag;
    }
  }
}

struct ErrorCase {
  const char* from;
  const char* to;
  entrain_status status;
  const char* pointer;
  const char* in_message;
};

TEST(FormsErrors, NameTheFieldAndTheRange) {
  const ErrorCase cases[] = {
      {"\"n_phi\": 0.5", "\"n_phi\": 7", ENTRAIN_ERR_OUT_OF_RANGE, "/materials/all-new/threshold/n_phi", "[0.1, 4]"},
      {"\"value\": 0.9,", "\"value\": -1,", ENTRAIN_ERR_OUT_OF_RANGE, "/materials/all-new/threshold/c_phi/value",
       "[0, 1000]"},
      {"\"form\": \"eq12-cohesion-power\"", "\"form\": \"eq12-cubic\"", ENTRAIN_ERR_UNKNOWN_VALUE,
       "/materials/all-new/threshold/form", "eq12-cohesion-power"},
      {"\"form\": \"eq12-cohesion-power\"", "\"law\": \"shao_lu_2000\"", ENTRAIN_ERR_MISSING_FIELD,
       "/materials/all-new/threshold/form", "jia-wang-eq12"},
      {"\"m\": 2.0", "\"m\": 11", ENTRAIN_ERR_OUT_OF_RANGE, "/materials/all-new/rate/m", "[-5, 10]"},
      {"\"m\": 2.0", "\"k\": 2.0", ENTRAIN_ERR_UNKNOWN_FIELD, "/materials/all-new/rate/k", "m"},
      {"\"shape_k\": 3.5", "\"shape_k\": 0", ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/takeoff_speed/spread/shape_k", "[0.2, 50]"},
      {"\"rule\": \"constant_shape\"", "\"rule\": \"constant_sigma_ln\"", ENTRAIN_ERR_UNKNOWN_VALUE,
       "/materials/all-new/takeoff_speed/spread/rule", "constant_shape"},
      {"\"scale_deg\": 15.0", "\"scale_deg\": 90.0", ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/takeoff_angle_alpha/scale_deg", "(0, 90)"},
      {"\"launch_reference_height_d\": 1.5", "\"launch_reference_height_d\": -1", ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/launch_reference_height_d", "[0, 100]"},
      {"\"distribution\": \"weibull\"", "\"distribution\": \"gamma\"", ENTRAIN_ERR_UNKNOWN_VALUE,
       "/materials/all-new/takeoff_speed/distribution", "weibull"},
  };
  for (const ErrorCase& c : cases) {
    Loaded l(forms_with(c.from, c.to));
    EXPECT_EQ(l.st, c.status) << c.to << ": " << l.e.message;
    EXPECT_STREQ(l.e.json_pointer, c.pointer) << c.to << ": " << l.e.message;
    EXPECT_NE(std::string(l.e.message).find(c.in_message), std::string::npos) << c.to << ": " << l.e.message;
  }
}

// Version 1 stays version 1: the new fields and shapes are refused there.
TEST(FormsErrors, Version1RefusesVersion2Fields) {
  const std::string v1 = slurp(kVersion1Path);
  std::string t = v1;
  t.replace(t.find("\"constants\""), 11, "\"launch_reference_height_d\": 1.0, \"constants\"");
  Loaded h(t);
  EXPECT_EQ(h.st, ENTRAIN_ERR_UNKNOWN_FIELD) << h.e.message;
  EXPECT_STREQ(h.e.json_pointer, "/materials/sand/launch_reference_height_d");
  t = v1;
  t.replace(t.find("\"constants\""), 11,
            "\"domain\": {\"diameter_m\": {\"min\": 2e-4, \"max\": 6e-4}, \"F_phi_over_weight\": {\"min\": 0, \"max\": 50}}, "
            "\"constants\"");
  Loaded dm(t);
  EXPECT_EQ(dm.st, ENTRAIN_ERR_UNKNOWN_FIELD) << dm.e.message;
  EXPECT_STREQ(dm.e.json_pointer, "/materials/sand/domain");
  t = v1;
  t.replace(t.find("\"distribution\": \"lognormal\""), 27, "\"distribution\": \"weibull\"");
  Loaded w(t);
  EXPECT_EQ(w.st, ENTRAIN_ERR_UNKNOWN_VALUE) << w.e.message;
  // A version 2 file must name its forms.
  t = v1;
  t.replace(t.find("\"version\": 1"), 12, "\"version\": 2");
  Loaded f(t);
  EXPECT_EQ(f.st, ENTRAIN_ERR_MISSING_FIELD) << f.e.message;
  EXPECT_STREQ(f.e.json_pointer, "/materials/sand/threshold/form");
}

}  // namespace
