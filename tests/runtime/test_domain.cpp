// The calibrated domain (docs/runtime.md, "Calibrated domain"; docs/scheme-format.md, "domain"):
// the query, each policy inside, on the edge of and outside the domain for every threshold and
// rate form, the batched calls' counts, old files (domain unknown), the policy's handle and
// per-call settings and their bad values, and the loader's errors for a malformed domain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "entrain/entrain.h"
#include "entrain/entrain.hpp"

namespace {

using json = nlohmann::json;
constexpr double kNaN = NAN;
constexpr int kOW = ENTRAIN_COHESION_F_PHI_OVER_WEIGHT;
constexpr entrain_domain_policy kPolicies[] = {ENTRAIN_DOMAIN_EXTRAPOLATE, ENTRAIN_DOMAIN_CLAMP, ENTRAIN_DOMAIN_REFUSE};

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

const std::string kForms = slurp(ENTRAIN_TEST_DATA_DIR "/forms-v2.json");
const std::string kTable = slurp(ENTRAIN_TEST_DATA_DIR "/forms-v2-table.json");
const std::string kThresholdTable = slurp(ENTRAIN_TEST_DATA_DIR "/forms-v2-threshold-table.json");
const std::string kVersion1 = slurp(ENTRAIN_TEST_DATA_DIR "/table3-version1.json");

// `text` with its first `from` replaced by `to`.
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// One material of a test file, named by the form under test. Every one states the domain of
// the test files: d in [200, 600] um, F_phi/G in [0, 50], u*/u*t in [1.25, 2], u* in [0.2, 20] m/s.
struct Form {
  std::string name;
  entrain::Scheme s;
  int m;
};

Form form(const std::string& name, const std::string& text, const std::string& material) {
  entrain::Scheme s = entrain::Scheme::load_buffer(text);
  const int m = s.material(material);
  return {name, std::move(s), m};
}

std::vector<Form> threshold_forms() {
  std::vector<Form> f;
  f.push_back(form("jia-wang-eq12", kForms, "seed-forms"));
  f.push_back(form("eq12-cohesion-power", kForms, "all-new"));
  f.push_back(form("eq12-diameter-power",
                   with(with(kForms, "\"form\": \"eq12-cohesion-power\"", "\"form\": \"eq12-diameter-power\""),
                        "\"n_phi\": 0.5", "\"n_phi\": 0.5, \"p_d\": 0.3"),
                   "all-new"));
  f.push_back(form("eq12-diameter-powers", kTable, "table-and-powers"));
  f.push_back(form("threshold-table", kThresholdTable, "threshold-table"));
  return f;
}

std::vector<Form> rate_forms() {
  std::vector<Form> f;
  f.push_back(form("shao-2008-eq13", kForms, "seed-forms"));
  f.push_back(form("eq13-ratio-power", kForms, "all-new"));
  f.push_back(form("eq13-threshold-power",
                   with(with(kForms, "\"form\": \"eq13-ratio-power\"", "\"form\": \"eq13-threshold-power\""),
                        "\"m\": 2.0", "\"m\": 2.0, \"q\": 0.5"),
                   "all-new"));
  f.push_back(form("power-table", kTable, "table-and-powers"));
  f.push_back(form("power-table, threshold-table", kThresholdTable, "threshold-table"));
  return f;
}

double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

bool contains(const char* text, const std::string& part) { return std::string(text).find(part) != std::string::npos; }

// The threshold at (d, F_phi/G) through the C API under `policy`.
entrain_status threshold(const Form& f, double d, double F, int policy, double& ut, entrain_error& e) {
  return entrain_threshold_with_policy(f.s.get(), f.m, d, kOW, F, nullptr, policy, &ut, &e);
}

TEST(Domain, TheQueryGivesWhatTheFileStates) {
  const entrain::Scheme s = entrain::Scheme::load_buffer(kForms);
  const entrain_domain d = s.domain(s.material("all-new"));
  EXPECT_EQ(d.known, 1);
  EXPECT_EQ(d.diameter_min_m, 2e-4);
  EXPECT_EQ(d.diameter_max_m, 6e-4);
  EXPECT_EQ(d.F_phi_over_weight_min, 0.0);
  EXPECT_EQ(d.F_phi_over_weight_max, 50.0);
  EXPECT_EQ(d.u_star_over_threshold_min, 1.25);
  EXPECT_EQ(d.u_star_over_threshold_max, 2.0);
  EXPECT_EQ(d.u_star_min_m_s, 0.2);
  EXPECT_EQ(d.u_star_max_m_s, 20.0);
  ASSERT_EQ(d.n_diameters, 4);
  EXPECT_EQ(d.diameters_m[2], 4e-4);
  ASSERT_EQ(d.n_F_phi_over_weight, 4);
  EXPECT_EQ(d.F_phi_over_weight[1], 2.0);
  // A version 2 material without "domain": unknown, everything NaN.
  const entrain_domain u = s.domain(s.material("weibull-speed"));
  EXPECT_EQ(u.known, 0);
  EXPECT_TRUE(std::isnan(u.diameter_min_m) && std::isnan(u.F_phi_over_weight_max) &&
              std::isnan(u.u_star_over_threshold_max) && std::isnan(u.u_star_max_m_s));
  EXPECT_EQ(u.n_diameters, 0);
  EXPECT_EQ(u.n_F_phi_over_weight, 0);
  // A version 1 file: unknown.
  const entrain::Scheme v1 = entrain::Scheme::load_buffer(kVersion1);
  for (int m = 0; m < v1.material_count(); ++m) EXPECT_EQ(v1.domain(m).known, 0);
  // The embedded default states the seed's Table 2: 200-600 um at its four diameters, 0-50 G
  // without levels, no u* of its rate runs.
  const entrain::Scheme t3 = entrain::Scheme::load_default();
  for (int m = 0; m < t3.material_count(); ++m) {
    const entrain_domain q = t3.domain(m);
    EXPECT_EQ(q.known, 1) << m;
    EXPECT_EQ(q.diameter_min_m, 2e-4);
    EXPECT_EQ(q.diameter_max_m, 6e-4);
    EXPECT_EQ(q.n_diameters, 4);
    EXPECT_EQ(q.diameters_m[3], 6e-4);
    EXPECT_EQ(q.F_phi_over_weight_min, 0.0);
    EXPECT_EQ(q.F_phi_over_weight_max, 50.0);
    EXPECT_EQ(q.n_F_phi_over_weight, 0);
    EXPECT_TRUE(std::isnan(q.u_star_over_threshold_max) && std::isnan(q.u_star_max_m_s));
  }
  entrain_domain out{};
  entrain_error e{};
  EXPECT_EQ(entrain_scheme_domain(s.get(), 9, &out, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(e.message, "material index 9")) << e.message;
  EXPECT_EQ(entrain_scheme_domain(s.get(), 0, nullptr, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_scheme_domain(nullptr, 0, &out, &e), ENTRAIN_ERR_NULL_ARGUMENT);
}

// Inside and on the edge every policy gives extrapolate's bits; outside, clamp gives the law at
// the nearest point (d and F_phi/G clamped) and refuse a status naming the field and the domain.
TEST(Domain, ThresholdUnderEachPolicyForEveryForm) {
  const double inside[][2] = {{3e-4, 10.0}, {2e-4, 0.0}, {6e-4, 50.0}, {2e-4, 50.0}, {6e-4, 0.0}};
  struct Out {
    double d, F;
    const char *field, *domain, *pointer;
  };
  const Out outside[] = {{1e-3, 10.0, "diameter_m = 0.001 m", "d in [0.0002, 0.0006] m", "/diameter_m"},
                         {1e-4, 0.0, "diameter_m = 0.0001 m", "d in [0.0002, 0.0006] m", "/diameter_m"},
                         {3e-4, 200.0, "F_phi/G = 200", "F_phi/G in [0, 50]", "/F_phi_over_weight"},
                         {5e-3, 500.0, "diameter_m = 0.005 m", "d in [0.0002, 0.0006] m", "/diameter_m"}};
  for (const Form& f : threshold_forms()) {
    for (const auto& p : inside) {
      const double ext = f.s.threshold(f.m, p[0], ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, p[1]);  // the handle's: extrapolate
      for (entrain_domain_policy pol : kPolicies)
        EXPECT_EQ(f.s.threshold(f.m, p[0], ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, p[1], nullptr, pol), ext)
            << f.name << " d " << p[0] << " F " << p[1] << " policy " << pol;
    }
    for (const Out& o : outside) {
      double ext = 0, clamped = 0, at_edge = 0, refused = 0;
      entrain_error e{};
      ASSERT_EQ(threshold(f, o.d, o.F, ENTRAIN_DOMAIN_EXTRAPOLATE, ext, e), ENTRAIN_OK);
      ASSERT_EQ(threshold(f, o.d, o.F, ENTRAIN_DOMAIN_CLAMP, clamped, e), ENTRAIN_OK) << e.message;
      ASSERT_EQ(threshold(f, clampd(o.d, 2e-4, 6e-4), clampd(o.F, 0, 50), ENTRAIN_DOMAIN_EXTRAPOLATE, at_edge, e),
                ENTRAIN_OK);
      EXPECT_EQ(clamped, at_edge) << f.name << " " << o.field;
      EXPECT_NE(clamped, ext) << f.name << " " << o.field;
      EXPECT_EQ(threshold(f, o.d, o.F, ENTRAIN_DOMAIN_REFUSE, refused, e), ENTRAIN_ERR_OUTSIDE_DOMAIN) << f.name;
      EXPECT_TRUE(std::isnan(refused));
      EXPECT_EQ(e.code, ENTRAIN_ERR_OUTSIDE_DOMAIN);
      EXPECT_TRUE(contains(e.message, o.field)) << e.message;
      EXPECT_TRUE(contains(e.message, o.domain)) << e.message;
      EXPECT_TRUE(contains(e.message, "(domain policy: refuse)")) << e.message;
      EXPECT_TRUE(contains(e.json_pointer, std::string("/domain") + o.pointer)) << e.json_pointer;
    }
    // The other cohesion kinds are placed as F_phi/G: 200 G as a force in N or as gamma in N/m.
    const double d = 3e-4, rho_p = f.s.params(f.m).particle_density_kg_m3;
    const double G = rho_p * (3.14159265358979323846 / 6.0) * d * d * d * 9.8;
    const double at_50 = f.s.threshold(f.m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 50.0);
    EXPECT_EQ(f.s.threshold(f.m, d, ENTRAIN_COHESION_F_PHI_N, 200.0 * G, nullptr, ENTRAIN_DOMAIN_CLAMP), at_50) << f.name;
    EXPECT_EQ(f.s.threshold(f.m, d, ENTRAIN_COHESION_GAMMA_N_M, 200.0 * G / d, nullptr, ENTRAIN_DOMAIN_CLAMP), at_50)
        << f.name;
    EXPECT_THROW(f.s.threshold(f.m, d, ENTRAIN_COHESION_F_PHI_N, 200.0 * G, nullptr, ENTRAIN_DOMAIN_REFUSE), entrain::Error);
    // The material's default cohesion (2 G) is inside.
    EXPECT_EQ(f.s.threshold(f.m, d, ENTRAIN_COHESION_SCHEME_DEFAULT, 0, nullptr, ENTRAIN_DOMAIN_REFUSE), f.s.threshold(f.m, d));
  }
}

// A rate point: d, the threshold's cohesion F_phi/G (u*t the scheme's own there, times ut_factor)
// and u*/u*t.
struct RatePoint {
  double d, F, ut_factor, ratio;
};

double rate(const Form& f, double d, double us, double ut, int policy, entrain_status& st, entrain_error& e) {
  double r = 0;
  st = entrain_rate_with_policy(f.s.get(), f.m, d, us, ut, policy, &r, &e);
  return r;
}

TEST(Domain, RateUnderEachPolicyForEveryForm) {
  // Inside and on the edges; below the threshold (zero) and between it and the smallest
  // measured u*/u*t (1.25), which no policy moves.
  const RatePoint inside[] = {{3e-4, 10, 1, 1.6}, {2e-4, 0, 1, 1.25}, {6e-4, 50, 1, 2.0}, {6e-4, 0, 1, 2.0},
                              {2e-4, 50, 1, 2.0}, {3e-4, 10, 1, 0.5}, {3e-4, 10, 1, 1.1}, {3e-4, 10, 1, 1.0}};
  struct Out {
    RatePoint p;
    const char* field;
  };
  const Out outside[] = {{{1e-3, 0, 1, 1.5}, "diameter_m = 0.001 m"},
                         {{1e-4, 10, 1, 1.5}, "diameter_m = 0.0001 m"},
                         {{3e-4, 10, 1, 3.0}, "u_star_m_s / u_star_t_m_s = 3"},
                         {{3e-4, 50, 1.5, 1.6}, "u_star_t_m_s = "},
                         {{3e-4, 0, 0.5, 1.6}, "u_star_t_m_s = "}};
  for (const Form& f : rate_forms()) {
    auto ut_at = [&](double d, double F) { return f.s.threshold(f.m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F); };
    for (const RatePoint& p : inside) {
      const double ut = ut_at(p.d, p.F) * p.ut_factor, us = p.ratio * ut;
      const double ext = f.s.rate(f.m, p.d, us, ut);
      for (entrain_domain_policy pol : kPolicies)
        EXPECT_EQ(f.s.rate(f.m, p.d, us, ut, pol), ext) << f.name << " d " << p.d << " ratio " << p.ratio << " policy " << pol;
    }
    for (const Out& o : outside) {
      const RatePoint& p = o.p;
      const double ut = ut_at(p.d, p.F) * p.ut_factor, us = p.ratio * ut;
      // The nearest point: d clamped, u*t into the band of the thresholds at that d over
      // F_phi/G in [0, 50], u*/u*t kept (at most 2).
      const double d2 = clampd(p.d, 2e-4, 6e-4);
      const double ut2 = clampd(ut, ut_at(d2, 0.0), ut_at(d2, 50.0));
      const double r = us / ut;
      const double us2 = ut2 == ut ? (us <= 2.0 * ut ? us : 2.0 * ut) : (r < 2.0 ? r : 2.0) * ut2;
      entrain_status st;
      entrain_error e{};
      const double ext = rate(f, p.d, us, ut, ENTRAIN_DOMAIN_EXTRAPOLATE, st, e);
      ASSERT_EQ(st, ENTRAIN_OK) << f.name << " " << e.message;
      const double clamped = rate(f, p.d, us, ut, ENTRAIN_DOMAIN_CLAMP, st, e);
      ASSERT_EQ(st, ENTRAIN_OK) << f.name << " " << e.message;
      EXPECT_EQ(clamped, f.s.rate(f.m, d2, us2, ut2)) << f.name << " " << o.field;
      EXPECT_NE(clamped, ext) << f.name << " " << o.field;
      const double refused = rate(f, p.d, us, ut, ENTRAIN_DOMAIN_REFUSE, st, e);
      EXPECT_EQ(st, ENTRAIN_ERR_OUTSIDE_DOMAIN) << f.name << " " << o.field;
      EXPECT_TRUE(std::isnan(refused));
      EXPECT_TRUE(contains(e.message, o.field)) << e.message;
      EXPECT_TRUE(contains(e.message, "outside the calibrated domain of material")) << e.message;
      // The expected count is the rate times A dt under every policy.
      double n = 0;
      ASSERT_EQ(entrain_expected_count_with_policy(f.s.get(), f.m, p.d, us, ut, 1e-4, 1e-3, ENTRAIN_DOMAIN_CLAMP, &n, &e),
                ENTRAIN_OK);
      EXPECT_EQ(n, clamped * 1e-4 * 1e-3);
      EXPECT_EQ(entrain_expected_count_with_policy(f.s.get(), f.m, p.d, us, ut, 1e-4, 1e-3, ENTRAIN_DOMAIN_REFUSE, &n, &e),
                ENTRAIN_ERR_OUTSIDE_DOMAIN);
      EXPECT_TRUE(std::isnan(n));
    }
  }
}

// Old files (and version 2 materials without "domain") are "domain unknown": extrapolate serves
// them as before; clamp and refuse cannot place any point and refuse it.
TEST(Domain, UnknownDomainsAreRefusedUnderClampAndRefuse) {
  const entrain::Scheme v1 = entrain::Scheme::load_buffer(kVersion1);
  const entrain::Scheme t3 = entrain::Scheme::load_default();
  EXPECT_EQ(v1.threshold(0, 3e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 2.0, nullptr, ENTRAIN_DOMAIN_EXTRAPOLATE),
            t3.threshold(0, 3e-4, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 2.0));
  for (int pol : {ENTRAIN_DOMAIN_CLAMP, ENTRAIN_DOMAIN_REFUSE}) {
    double ut = 0;
    entrain_error e{};
    EXPECT_EQ(entrain_threshold_with_policy(v1.get(), 0, 3e-4, kOW, 2.0, nullptr, pol, &ut, &e),
              ENTRAIN_ERR_OUTSIDE_DOMAIN);
    EXPECT_TRUE(std::isnan(ut));
    EXPECT_TRUE(contains(e.message, "domain unknown")) << e.message;
    EXPECT_STREQ(e.json_pointer, "/materials/sand/domain");
    double r = 0;
    EXPECT_EQ(entrain_rate_with_policy(v1.get(), 0, 3e-4, 0.5, 0.3, pol, &r, &e), ENTRAIN_ERR_OUTSIDE_DOMAIN);
    // Batched: every good element refused (NaN and counted), the bad one counted once.
    const double us[3] = {0.5, 0.6, -1.0}, d = 3e-4, area = 1e-4;
    double c[3], u[3], v[3], w[3];
    entrain_options o;
    entrain_options_init(&o);
    o.domain_policy = pol;
    const entrain_batch b{3, 1, 0, 1, 0};
    size_t bad = 0;
    EXPECT_EQ(entrain_sample_counts(v1.get(), 0, &o, 1, 1, &b, {us, 1, 0}, {&d, 0, 0}, {nullptr, 0, 0}, {&area, 0, 0},
                                    1e-3, {c, 1, 0}, {nullptr, 0, 0}, &bad, &e),
              ENTRAIN_BAD_ELEMENTS);
    EXPECT_EQ(bad, 3u);
    EXPECT_TRUE(std::isnan(c[0]) && std::isnan(c[1]));
    EXPECT_TRUE(contains(e.message, "2 refused: NaN")) << e.message;
    EXPECT_EQ(entrain_sample_launch(v1.get(), 0, &o, 1, 1, &b, {us, 1, 0}, {&d, 0, 0}, {u, 1, 0}, {v, 1, 0}, {w, 1, 0},
                                    &bad, &e),
              ENTRAIN_BAD_ELEMENTS);
    EXPECT_EQ(bad, 3u);
    EXPECT_TRUE(std::isnan(u[0]) && std::isnan(w[1]));
  }
  // The default states d and F_phi but no u* of its rate runs: thresholds are placed; a rate
  // above the threshold and a launch are not (at or below the threshold the rate is 0 anyway).
  EXPECT_EQ(t3.threshold(0, 2.5e-4, ENTRAIN_COHESION_SCHEME_DEFAULT, 0, nullptr, ENTRAIN_DOMAIN_REFUSE), t3.threshold(0, 2.5e-4));
  EXPECT_THROW(t3.threshold(0, 1e-3, ENTRAIN_COHESION_SCHEME_DEFAULT, 0, nullptr, ENTRAIN_DOMAIN_REFUSE), entrain::Error);
  const double ut = t3.threshold(0, 2.5e-4);
  EXPECT_EQ(t3.rate(0, 2.5e-4, 0.9 * ut, ut, ENTRAIN_DOMAIN_REFUSE), 0.0);
  try {
    t3.rate(0, 2.5e-4, 1.5 * ut, ut, ENTRAIN_DOMAIN_CLAMP);
    ADD_FAILURE() << "a rate above the threshold was placed in a domain without u*/u*t";
  } catch (const entrain::Error& e) {
    EXPECT_EQ(e.code(), ENTRAIN_ERR_OUTSIDE_DOMAIN);
    EXPECT_TRUE(contains(e.detail(), "states no u*/u*t range")) << e.detail();
    EXPECT_STREQ(e.json_pointer(), "/materials/sand/domain/u_star_over_threshold");
  }
  double u = 0, v = 0, w = 0;
  const double us = 0.5, d = 2.5e-4;
  entrain::Options o;
  o.domain(ENTRAIN_DOMAIN_CLAMP);
  const entrain::BatchResult r =
      t3.sample_launch(0, &o, 1, 1, entrain::batch(1), {&us, 0, 0}, {&d, 0, 0}, {&u, 0, 0}, {&v, 0, 0}, {&w, 0, 0});
  EXPECT_EQ(r.n_bad, 1u);
  EXPECT_TRUE(std::isnan(u));
}

// Counts: cells inside keep their bits under every policy; cells outside are counted in n_bad,
// clamped ones at the scalar calls' clamped mean, refused ones NaN (also with the checks off).
TEST(Domain, BatchedCountsCountTheCellsOutside) {
  for (const Form& f : rate_forms()) {
    auto ut_at = [&](double d, double F) { return f.s.threshold(f.m, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F); };
    // inside, d outside, bad u*, u*/u*t outside, on the edge
    const std::vector<double> d = {3e-4, 1e-3, 3e-4, 3e-4, 6e-4};
    std::vector<double> ut = {ut_at(3e-4, 10), ut_at(1e-3, 0), ut_at(3e-4, 10), ut_at(3e-4, 10), ut_at(6e-4, 50)};
    std::vector<double> us = {1.6 * ut[0], 1.5 * ut[1], -1.0, 3.0 * ut[3], 2.0 * ut[4]};
    const double area = 1e-4, dt = 1e-9;
    const size_t n = d.size();
    auto run = [&](int pol, int check, std::vector<double>& c, std::vector<double>& ex, size_t& bad, entrain_error& e) {
      entrain_options o;
      entrain_options_init(&o);
      o.domain_policy = pol;
      o.check_inputs = check;
      c.assign(n, 0.0);
      ex.assign(n, 0.0);
      const entrain_batch b{n, 1, 100, 1, 0};
      return entrain_sample_counts(f.s.get(), f.m, &o, 3, 4, &b, {us.data(), 1, 0}, {d.data(), 1, 0}, {ut.data(), 1, 0},
                                   {&area, 0, 0}, dt, {c.data(), 1, 0}, {ex.data(), 1, 0}, &bad, &e);
    };
    std::vector<double> c0, e0, c1, e1, c2, e2;
    size_t bad = 0;
    entrain_error e{};
    EXPECT_EQ(run(ENTRAIN_DOMAIN_SCHEME, 1, c0, e0, bad, e), ENTRAIN_BAD_ELEMENTS);
    EXPECT_EQ(bad, 1u) << f.name;  // extrapolate: only the bad u*
    EXPECT_EQ(run(ENTRAIN_DOMAIN_CLAMP, 1, c1, e1, bad, e), ENTRAIN_BAD_ELEMENTS);
    EXPECT_EQ(bad, 3u) << f.name;
    EXPECT_TRUE(contains(e.message, "2 cells outside the calibrated domain (2 clamped to it)")) << e.message;
    for (size_t i : {size_t(1), size_t(3)}) {
      double x = 0;
      ASSERT_EQ(entrain_expected_count_with_policy(f.s.get(), f.m, d[i], us[i], ut[i], area, dt, ENTRAIN_DOMAIN_CLAMP, &x,
                                                   nullptr),
                ENTRAIN_OK);
      EXPECT_EQ(e1[i], x) << f.name << " cell " << i;
      EXPECT_NE(e1[i], e0[i]) << f.name << " cell " << i;
    }
    EXPECT_EQ(run(ENTRAIN_DOMAIN_REFUSE, 1, c2, e2, bad, e), ENTRAIN_BAD_ELEMENTS);
    EXPECT_EQ(bad, 3u);
    EXPECT_TRUE(contains(e.message, "1 of 5 cells had invalid input")) << e.message;
    EXPECT_TRUE(contains(e.message, "2 refused: NaN")) << e.message;
    for (size_t i : {size_t(1), size_t(3)}) EXPECT_TRUE(std::isnan(c2[i]) && std::isnan(e2[i])) << i;
    for (size_t i : {size_t(0), size_t(4)}) {
      EXPECT_EQ(std::memcmp(&c0[i], &c1[i], sizeof(double)), 0) << f.name << " " << i;
      EXPECT_EQ(std::memcmp(&c0[i], &c2[i], sizeof(double)), 0) << f.name << " " << i;
      EXPECT_EQ(e0[i], e1[i]);
      EXPECT_EQ(e0[i], e2[i]);
    }
    // With the element checks off, refuse still refuses.
    run(ENTRAIN_DOMAIN_REFUSE, 0, c2, e2, bad, e);
    EXPECT_TRUE(std::isnan(c2[1]) && std::isnan(c2[3]));
    EXPECT_EQ(bad, 2u);
  }
}

// Counts with the scheme's own threshold (u_star_t.data NULL) are the threshold call then the
// rate call, both under the policy.
TEST(Domain, BatchedCountsWithTheOwnThresholdComposeTheScalarCalls) {
  const entrain::Scheme s = entrain::Scheme::load_buffer(kForms);
  const int m = s.material("all-new");
  const std::vector<double> d = {3e-4, 1e-3, 1e-4};
  std::vector<double> us(3);
  for (size_t i = 0; i < 3; ++i) us[i] = 1.5 * s.threshold(m, d[i]);
  const double area = 1e-4, dt = 1e-9;
  for (entrain_domain_policy pol : kPolicies) {
    std::vector<double> c(3), ex(3);
    entrain::Options o;
    o.domain(pol);
    const entrain::BatchResult r = s.sample_counts(m, &o, 1, 2, {3, 1, 0, 1, 0}, {us.data(), 1, 0}, {d.data(), 1, 0},
                                                   {nullptr, 0, 0}, {&area, 0, 0}, dt, {c.data(), 1, 0}, {ex.data(), 1, 0});
    EXPECT_EQ(r.n_bad, pol == ENTRAIN_DOMAIN_EXTRAPOLATE ? 0u : 2u) << pol;
    for (size_t i = 0; i < 3; ++i) {
      double ut = 0, x = 0;
      entrain_error e{};
      const entrain_status st = entrain_threshold_with_policy(s.get(), m, d[i], ENTRAIN_COHESION_SCHEME_DEFAULT, 0, nullptr,
                                                              pol, &ut, &e);
      if (st == ENTRAIN_OK) {
        ASSERT_EQ(entrain_expected_count_with_policy(s.get(), m, d[i], us[i], ut, area, dt, pol, &x, &e), ENTRAIN_OK);
        EXPECT_EQ(ex[i], x) << pol << " " << i;
      } else {
        EXPECT_TRUE(pol == ENTRAIN_DOMAIN_REFUSE && std::isnan(ex[i])) << pol << " " << i;
      }
    }
  }
}

// Launches: the domain of an event is (d, u*); inside, every policy gives extrapolate's bits;
// a clamped event is the event sampled at the clamped (d, u*) with the same id; a refused one is
// NaN. The classic launch models are no fit of the scheme and are not placed.
TEST(Domain, BatchedLaunchCountsTheEventsOutside) {
  const entrain::Scheme s = entrain::Scheme::load_buffer(kForms);
  const int m = s.material("all-new");
  const std::vector<double> us = {0.5, 0.5, 30.0, -1.0, 0.2, 0.1}, d = {3e-4, 1e-3, 3e-4, 3e-4, 2e-4, 6e-4};
  const std::vector<double> us_c = {0.5, 0.5, 20.0, -1.0, 0.2, 0.2}, d_c = {3e-4, 6e-4, 3e-4, 3e-4, 2e-4, 6e-4};
  const size_t n = us.size();
  for (bool fast : {false, true}) {
    auto run = [&](const std::vector<double>& u_in, const std::vector<double>& d_in, int pol, int model,
                   std::vector<double>& out, size_t& bad) {
      out.assign(3 * n, 0.0);
      entrain::Options o;
      o.fast(fast).domain(static_cast<entrain_domain_policy>(pol)).model(static_cast<entrain_launch_model>(model));
      bad = s.sample_launch(m, &o, 5, 6, entrain::batch(n, 40), {u_in.data(), 1, 0}, {d_in.data(), 1, 0},
                            {out.data(), 1, 0}, {out.data() + n, 1, 0}, {out.data() + 2 * n, 1, 0})
                .n_bad;
    };
    std::vector<double> ext, clamped, at_clamped, refused;
    size_t bad = 0;
    run(us, d, ENTRAIN_DOMAIN_EXTRAPOLATE, ENTRAIN_LAUNCH_SCHEME, ext, bad);
    EXPECT_EQ(bad, 1u);
    run(us, d, ENTRAIN_DOMAIN_CLAMP, ENTRAIN_LAUNCH_SCHEME, clamped, bad);
    EXPECT_EQ(bad, 4u) << fast;  // three outside, one bad
    run(us_c, d_c, ENTRAIN_DOMAIN_EXTRAPOLATE, ENTRAIN_LAUNCH_SCHEME, at_clamped, bad);
    for (size_t i = 0; i < 3 * n; ++i) {
      if (i % n == 3) continue;  // the bad event: NaN in both
      EXPECT_EQ(clamped[i], at_clamped[i]) << fast << " " << i;
    }
    EXPECT_NE(clamped[2], ext[2]);
    run(us, d, ENTRAIN_DOMAIN_REFUSE, ENTRAIN_LAUNCH_SCHEME, refused, bad);
    EXPECT_EQ(bad, 4u);
    for (size_t i : {size_t(1), size_t(2), size_t(5)}) EXPECT_TRUE(std::isnan(refused[i]) && std::isnan(refused[2 * n + i]));
    for (size_t i : {size_t(0), size_t(4)})
      for (size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(std::memcmp(&refused[k * n + i], &ext[k * n + i], sizeof(double)), 0) << fast << " " << i;
        EXPECT_EQ(std::memcmp(&clamped[k * n + i], &ext[k * n + i], sizeof(double)), 0) << fast << " " << i;
      }
    run(us, d, ENTRAIN_DOMAIN_REFUSE, ENTRAIN_LAUNCH_ANDERSON_HAFF, refused, bad);
    EXPECT_EQ(bad, 1u);
  }
}

TEST(Domain, PolicyPerHandleAndPerCall) {
  entrain::Scheme s = entrain::Scheme::load_buffer(kForms);
  const int m = s.material("all-new");
  EXPECT_EQ(s.domain_policy(), ENTRAIN_DOMAIN_EXTRAPOLATE);
  const double ext = s.threshold(m, 1e-3);
  s.set_domain_policy(ENTRAIN_DOMAIN_REFUSE);
  EXPECT_EQ(s.domain_policy(), ENTRAIN_DOMAIN_REFUSE);
  EXPECT_THROW(s.threshold(m, 1e-3), entrain::Error);  // the handle's policy
  EXPECT_EQ(s.threshold(m, 1e-3, ENTRAIN_COHESION_SCHEME_DEFAULT, 0, nullptr, ENTRAIN_DOMAIN_EXTRAPOLATE), ext);
  double ut = 0;
  EXPECT_EQ(entrain_threshold(s.get(), m, 1e-3, 0, 0, nullptr, &ut, nullptr), ENTRAIN_ERR_OUTSIDE_DOMAIN);
  // Batched calls take the handle's policy unless their options name one.
  const double us = 0.5, d = 1e-3;
  double u = 0, v = 0, w = 0;
  entrain::Options o;
  EXPECT_EQ(s.sample_launch(m, &o, 1, 1, entrain::batch(1), {&us, 0, 0}, {&d, 0, 0}, {&u, 0, 0}, {&v, 0, 0}, {&w, 0, 0}).n_bad,
            1u);
  o.domain(ENTRAIN_DOMAIN_EXTRAPOLATE);
  EXPECT_EQ(s.sample_launch(m, &o, 1, 1, entrain::batch(1), {&us, 0, 0}, {&d, 0, 0}, {&u, 0, 0}, {&v, 0, 0}, {&w, 0, 0}).n_bad,
            0u);
  // Bad values name the argument and the allowed ones.
  entrain_error e{};
  for (int bad : {0, 4, -1}) {
    EXPECT_EQ(entrain_scheme_set_domain_policy(const_cast<entrain_scheme*>(s.get()), bad, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
    EXPECT_TRUE(contains(e.message, "ENTRAIN_DOMAIN_EXTRAPOLATE (1), ENTRAIN_DOMAIN_CLAMP (2)")) << e.message;
  }
  EXPECT_EQ(s.domain_policy(), ENTRAIN_DOMAIN_REFUSE);  // unchanged by the refused values
  EXPECT_EQ(entrain_threshold_with_policy(s.get(), m, 3e-4, 0, 0, nullptr, 7, &ut, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(e.message, "domain_policy 7 is not one of ENTRAIN_DOMAIN_SCHEME (0")) << e.message;
  double r = 0;
  EXPECT_EQ(entrain_rate_with_policy(s.get(), m, 3e-4, 0.5, 0.3, -2, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  entrain_options oc;
  entrain_options_init(&oc);
  EXPECT_EQ(oc.domain_policy, ENTRAIN_DOMAIN_SCHEME);
  oc.domain_policy = 5;
  size_t nb = 0;
  const entrain_batch b{1, 1, 0, 1, 0};
  EXPECT_EQ(entrain_sample_launch(s.get(), m, &oc, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {&u, 0, 0}, {&v, 0, 0}, {&w, 0, 0}, &nb,
                                  &e),
            ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(e.message, "options.domain_policy 5")) << e.message;
  EXPECT_THROW(s.set_domain_policy(static_cast<entrain_domain_policy>(9)), entrain::Error);
  int p = 0;
  EXPECT_EQ(entrain_scheme_get_domain_policy(nullptr, &p, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_scheme_set_domain_policy(nullptr, ENTRAIN_DOMAIN_CLAMP, &e), ENTRAIN_ERR_NULL_ARGUMENT);
}

// A policy set before the handle is shared: threads sampling under it give the serial bits.
TEST(Domain, ThreadsShareAHandleWithItsPolicy) {
  entrain::Scheme s = entrain::Scheme::load_buffer(kTable);
  s.set_domain_policy(ENTRAIN_DOMAIN_CLAMP);
  const entrain::Scheme& shared = s;
  const int m = shared.material("table-and-powers");
  const size_t n = 4096;
  std::vector<double> us(n), d(n), serial(n), threaded(n);
  for (size_t i = 0; i < n; ++i) {
    d[i] = 1e-4 + 1e-6 * double(i % 700);  // inside and outside [200, 600] um
    us[i] = 0.3 + 0.01 * double(i % 97);
  }
  const double area = 1e-4;
  auto part = [&](size_t lo, size_t hi, std::vector<double>& out) {
    shared.sample_counts(m, nullptr, 8, 9, {hi - lo, 1, lo, 1, 0}, {us.data() + lo, 1, 0}, {d.data() + lo, 1, 0},
                         {nullptr, 0, 0}, {&area, 0, 0}, 1e-3, {out.data() + lo, 1, 0});
  };
  part(0, n, serial);
  std::vector<std::thread> pool;
  for (size_t t = 0; t < 4; ++t) pool.emplace_back(part, t * n / 4, (t + 1) * n / 4, std::ref(threaded));
  for (auto& th : pool) th.join();
  EXPECT_EQ(std::memcmp(serial.data(), threaded.data(), n * sizeof(double)), 0);
}

// The default states its domain and is otherwise the version 1 Table 3: the same internal form
// and thresholds and rates bit for bit (its launch and count bits are pinned by
// Sampler.GoldenValues, unchanged since the default was version 1).
TEST(Domain, TheDefaultIsTheVersion1Table3WithItsDomain) {
  const entrain::Scheme t3 = entrain::Scheme::load_default(), v1 = entrain::Scheme::load_buffer(kVersion1);
  for (int m = 0; m < 2; ++m) {
    const entrain_material_params a = t3.params(m), b = v1.params(m);
    EXPECT_EQ(a.threshold_form, b.threshold_form);
    EXPECT_EQ(a.rate_form, b.rate_form);
    EXPECT_EQ(a.xi, b.xi);
    EXPECT_EQ(a.speed_median_a_m_s, b.speed_median_a_m_s);
    EXPECT_EQ(a.speed_sigma_ln, b.speed_sigma_ln);
    EXPECT_EQ(a.alpha_median_rad, b.alpha_median_rad);
    for (double dd : {1e-4, 2e-4, 6e-4, 2e-3})
      for (double F : {0.0, 2.0, 50.0, 300.0}) {
        const double ut = t3.threshold(m, dd, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F);
        EXPECT_EQ(ut, v1.threshold(m, dd, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F));
        EXPECT_EQ(t3.rate(m, dd, 1.7 * ut, ut), v1.rate(m, dd, 1.7 * ut, ut));
      }
  }
}

// A malformed domain is refused with the JSON pointer of the field and the allowed range.
TEST(DomainErrors, TheLoaderNamesThePointerAndTheRange) {
  struct Case {
    const char* what;
    void (*edit)(json& dom);
    entrain_status status;
    const char *pointer, *in_message;
  };
  const Case cases[] = {
      {"max below min", [](json& j) { j["diameter_m"]["max"] = 1e-4; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/diameter_m/max", "[0.0002, 0.1]"},
      {"diameter beyond the field's range", [](json& j) { j["diameter_m"]["min"] = 0.0; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/diameter_m/min", "(0, 0.1]"},
      {"levels not ascending", [](json& j) { j["diameter_m"]["levels"][1] = 1e-4; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/diameter_m/levels/1", "(0.0002, 0.0006]"},
      {"a level outside [min, max]", [](json& j) { j["F_phi_over_weight"]["levels"][3] = 80.0; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/F_phi_over_weight/levels/3", "(10, 50]"},
      {"cohesion beyond the field's range", [](json& j) { j["F_phi_over_weight"]["max"] = 2000.0; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/F_phi_over_weight/max", "[0, 1000]"},
      {"u*/u*t at or below 1", [](json& j) { j["u_star_over_threshold"]["min"] = 1.0; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/u_star_over_threshold/min", "(1, 1000]"},
      {"u* not positive", [](json& j) { j["u_star_m_s"]["min"] = -0.1; }, ENTRAIN_ERR_OUT_OF_RANGE,
       "/materials/all-new/domain/u_star_m_s/min", "(0, 1000]"},
      {"no diameters", [](json& j) { j.erase("diameter_m"); }, ENTRAIN_ERR_MISSING_FIELD,
       "/materials/all-new/domain/diameter_m", "\"min\", \"max\""},
      {"no max", [](json& j) { j["F_phi_over_weight"].erase("max"); }, ENTRAIN_ERR_MISSING_FIELD,
       "/materials/all-new/domain/F_phi_over_weight/max", "[0, 1000]"},
      {"an unknown field", [](json& j) { j["u_star_max"] = 3.0; }, ENTRAIN_ERR_UNKNOWN_FIELD,
       "/materials/all-new/domain/u_star_max", "u_star_over_threshold"},
      {"levels on u*/u*t", [](json& j) { j["u_star_over_threshold"]["levels"] = json::array({1.5}); },
       ENTRAIN_ERR_UNKNOWN_FIELD, "/materials/all-new/domain/u_star_over_threshold/levels", "max"},
      {"levels not an array", [](json& j) { j["diameter_m"]["levels"] = "all"; }, ENTRAIN_ERR_WRONG_TYPE,
       "/materials/all-new/domain/diameter_m/levels", "1 to 64 numbers"},
      {"too many levels", [](json& j) { j["F_phi_over_weight"]["levels"] = json(std::vector<double>(65, 0.0)); },
       ENTRAIN_ERR_OUT_OF_RANGE, "/materials/all-new/domain/F_phi_over_weight/levels", "1 to 64 numbers, found 65"},
      {"a level not a number", [](json& j) { j["diameter_m"]["levels"][0] = "2e-4"; }, ENTRAIN_ERR_WRONG_TYPE,
       "/materials/all-new/domain/diameter_m/levels/0", "ascending"},
      {"source not a string", [](json& j) { j["source"] = 3; }, ENTRAIN_ERR_WRONG_TYPE, "/materials/all-new/domain/source",
       "string"},
      {"domain not an object", [](json& j) { j = json::array(); }, ENTRAIN_ERR_WRONG_TYPE, "/materials/all-new/domain",
       "calibrated domain"},
  };
  for (const Case& c : cases) {
    json doc = json::parse(kForms);
    c.edit(doc["materials"]["all-new"]["domain"]);
    const std::string text = doc.dump();
    entrain_scheme* s = nullptr;
    entrain_error e{};
    EXPECT_EQ(entrain_scheme_load_buffer(text.data(), text.size(), &s, &e), c.status) << c.what << ": " << e.message;
    EXPECT_STREQ(e.json_pointer, c.pointer) << c.what << ": " << e.message;
    EXPECT_TRUE(contains(e.message, c.in_message)) << c.what << ": " << e.message;
    entrain_scheme_free(s);
  }
}

}  // namespace
