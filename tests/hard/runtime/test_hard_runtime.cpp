// Runtime hard cases: u* just above threshold, 0, negative, NaN and huge; widths near
// zero and at their maximum; a batch of 1e8 elements. Each asserts that no NaN or Inf escapes
// unreported (every output is finite, or NaN and counted) and the physical expectation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "entrain/entrain.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string default_text() {
  size_t n = 0;
  const char* t = entrain_default_scheme_text(&n);
  return std::string(t, n);
}

std::string replace(std::string t, const std::string& from, const std::string& to) {
  for (size_t pos = t.find(from); pos != std::string::npos; pos = t.find(from, pos + to.size()))
    t.replace(pos, from.size(), to);
  return t;
}

class Hard : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(entrain_scheme_load_default(&s_, nullptr), ENTRAIN_OK); }
  void TearDown() override { entrain_scheme_free(s_); }

  // Samples launch vectors for the given u* values (snow, 200 um) with both transforms; checks
  // that each output is finite or (NaN and counted); returns the bad count of the exact pass.
  size_t launch_all(const entrain_scheme* s, const std::vector<double>& us, std::vector<double>& speed) {
    const size_t n = us.size();
    std::vector<double> u(n), v(n), w(n);
    const double d = 2e-4;
    size_t bad_exact = 0;
    for (int t = 0; t < 2; ++t) {
      entrain_options o;
      entrain_options_init(&o);
      o.transform = t;
      entrain_batch b{n, 1, 0, 1, 0};
      size_t bad = 0;
      const entrain_status st = entrain_sample_launch(s, 1, &o, 1, 1, &b, {us.data(), 1, 0}, {&d, 0, 0},
                                                      {u.data(), 1, 0}, {v.data(), 1, 0},
                                                      {w.data(), 1, 0}, &bad, nullptr);
      EXPECT_EQ(st, bad ? ENTRAIN_BAD_ELEMENTS : ENTRAIN_OK);
      size_t nan = 0;
      for (size_t i = 0; i < n; ++i) {
        const bool fin = std::isfinite(u[i]) && std::isfinite(v[i]) && std::isfinite(w[i]);
        const bool all_nan = std::isnan(u[i]) && std::isnan(v[i]) && std::isnan(w[i]);
        EXPECT_TRUE(fin || all_nan) << i;
        nan += all_nan;
        if (fin) {
          EXPECT_GE(u[i], 0.0);
          EXPECT_GE(w[i], 0.0);
        }
      }
      EXPECT_EQ(nan, bad);
      if (t == 0) {
        bad_exact = bad;
        speed.resize(n);
        for (size_t i = 0; i < n; ++i) speed[i] = std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]);
      }
    }
    return bad_exact;
  }
  entrain_scheme* s_ = nullptr;
};

TEST_F(Hard, UStarJustAboveThreshold) {
  double ut = 0, r = 0, n = 0;
  ASSERT_EQ(entrain_threshold(s_, 0, 2e-4, 0, 0, nullptr, &ut, nullptr), ENTRAIN_OK);
  const double just = std::nextafter(ut, kInf);
  ASSERT_EQ(entrain_rate(s_, 0, 2e-4, just, ut, &r, nullptr), ENTRAIN_OK);
  EXPECT_GT(r, 0.0);
  // N_e ~ 2 xi (u* - u*t)/d^3 with u* - u*t one ulp: tiny, positive, finite.
  EXPECT_NEAR(r, 2.0 * 1e-2 * (just - ut) / 8e-12, 1e-6 * r);
  ASSERT_EQ(entrain_expected_count(s_, 0, 2e-4, just, ut, 1.0, 1.0, &n, nullptr), ENTRAIN_OK);
  EXPECT_TRUE(std::isfinite(n) && n > 0 && n < 1e-5);
  EXPECT_EQ(entrain_rate(s_, 0, 2e-4, ut, ut, &r, nullptr), ENTRAIN_OK);
  EXPECT_EQ(r, 0.0);  // exactly at threshold: zero
  std::vector<double> sp;
  EXPECT_EQ(launch_all(s_, std::vector<double>(1000, just), sp), 0u);
}

TEST_F(Hard, ZeroNegativeNaNAndHugeUStar) {
  const std::vector<double> us = {0.0, -0.0, -1e-300, -0.5, NAN, -NAN, kInf, -kInf, 1e3, 1e6, 1e150, 1e300,
                                  std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()};
  std::vector<double> sp;
  const size_t bad = launch_all(s_, us, sp);
  // Bad: -1e-300, -0.5, NaN, -NaN, inf, -inf, and the overflowing 1e300 and DBL_MAX.
  EXPECT_GE(bad, 6u);
  EXPECT_LE(bad, 8u);
  EXPECT_TRUE(std::isfinite(sp[0]) && sp[0] > 0.0);  // u* = 0: the speed law's intercept
  EXPECT_TRUE(std::isfinite(sp[1]));                 // -0 is zero
  EXPECT_TRUE(std::isfinite(sp[8]) && std::isfinite(sp[9]) && std::isfinite(sp[10]));
  EXPECT_GT(sp[9], 1e4);                             // speed grows with u* (0.95 u* law)
  // Counts: u* = 0 and below threshold give exactly 0; the bad ones NaN and counted.
  const size_t n = us.size();
  std::vector<double> c(n), m(n);
  const double d = 2e-4, area = 1e-2;
  entrain_batch b{n, 1, 0, 1, 0};
  size_t nb = 0;
  EXPECT_EQ(entrain_sample_counts(s_, 1, nullptr, 1, 1, &b, {us.data(), 1, 0}, {&d, 0, 0},
                                  {nullptr, 0, 0}, {&area, 0, 0}, 1e-3, {c.data(), 1, 0},
                                  {m.data(), 1, 0}, &nb, nullptr),
            ENTRAIN_BAD_ELEMENTS);
  EXPECT_EQ(c[0], 0.0);
  EXPECT_EQ(m[0], 0.0);
  size_t nan = 0;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(std::isfinite(c[i]) || std::isnan(c[i])) << i;
    nan += std::isnan(c[i]);
  }
  EXPECT_EQ(nan, nb);
  EXPECT_TRUE(std::isnan(c[3]) && std::isnan(c[4]) && std::isnan(c[6]));
  EXPECT_TRUE(std::isfinite(c[9]) && c[9] > 0);  // u* = 1e6: a huge but finite mean
  // Single-value calls refuse bad u* with a message.
  double r = 0;
  entrain_error e{};
  EXPECT_EQ(entrain_rate(s_, 1, d, -0.5, 0.1, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_rate(s_, 1, d, NAN, 0.1, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_rate(s_, 1, d, kInf, 0.1, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_rate(s_, 1, 1e-300, 1e300, 0.1, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);  // overflow
  EXPECT_NE(std::string(e.message).find("overflows"), std::string::npos);
}

TEST_F(Hard, WidthsNearZero) {
  std::string t = default_text();
  t = replace(t, "\"std_over_mean\": { \"value\": 0.21 }", "\"std_over_mean\": { \"value\": 1e-12 }");
  t = replace(t, "\"sigma_ln\": { \"value\": 0.63 }", "\"sigma_ln\": { \"value\": 1e-12 }");
  t = replace(t, "\"std_deg\": { \"value\": 5.9 }", "\"std_deg\": { \"value\": 1e-12 }");
  entrain_scheme* s = nullptr;
  entrain_error e{};
  ASSERT_EQ(entrain_scheme_load_buffer(t.data(), t.size(), &s, &e), ENTRAIN_OK) << e.message;
  entrain_material_params p{};
  entrain_scheme_material_params(s, 1, &p, nullptr);
  EXPECT_GT(p.speed_sigma_ln, 0.0);
  std::vector<double> sp;
  EXPECT_EQ(launch_all(s, std::vector<double>(10000, 0.5), sp), 0u);
  // A near-degenerate law gives its median (= mean) to 1e-10.
  for (double x : sp) EXPECT_NEAR(x, 0.13 + 0.95 * 0.5, 1e-10);
  entrain_scheme_free(s);
}

TEST_F(Hard, WidthsAtTheirMaximum) {
  std::string t = default_text();
  t = replace(t, "\"sigma_ln\": { \"value\": 0.63 }", "\"sigma_ln\": { \"value\": 5 }");
  t = replace(t, "\"std_deg\": { \"value\": 5.9 }", "\"std_deg\": { \"value\": 1000 }");
  t = replace(t, "\"std_over_mean\": { \"value\": 0.21 }", "\"std_over_mean\": { \"value\": 100 }");
  entrain_scheme* s = nullptr;
  entrain_error e{};
  ASSERT_EQ(entrain_scheme_load_buffer(t.data(), t.size(), &s, &e), ENTRAIN_OK) << e.message;
  std::vector<double> sp;
  EXPECT_EQ(launch_all(s, std::vector<double>(20000, 0.5), sp), 0u);  // clamped angles, finite
  entrain_scheme_free(s);
  // Beyond the maximum: refused at load.
  t = replace(default_text(), "\"sigma_ln\": { \"value\": 0.63 }", "\"sigma_ln\": { \"value\": 5.0001 }");
  EXPECT_EQ(entrain_scheme_load_buffer(t.data(), t.size(), &s, &e), ENTRAIN_ERR_OUT_OF_RANGE);
}

TEST_F(Hard, HundredMillionElements) {
  // 1e8 cells as a 10^4 x 10^4 tile; the inputs broadcast (stride 0), so the memory is the
  // outputs: 0.8 GB for the counts, then 2.4 GB for the launch vectors.
  const size_t n0 = 10000, n1 = 10000, n = n0 * n1;
  const double us = 0.35, d = 2e-4, area = 1e-6, dt = 1e-4;
  {
    std::vector<double> c(n);
    entrain_batch b{n0, n1, 0, 1, int64_t(n0)};
    size_t bad = 1;
    ASSERT_EQ(entrain_sample_counts(s_, 0, nullptr, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {nullptr, 0, 0},
                                    {&area, 0, 0}, dt, {c.data(), 1, ptrdiff_t(n0)}, {nullptr, 0, 0},
                                    &bad, nullptr),
              ENTRAIN_OK);
    EXPECT_EQ(bad, 0u);
    double expected = 0;
    ASSERT_EQ(entrain_expected_count(s_, 0, d, us, 0.22851015478529613, area, dt, &expected, nullptr),
              ENTRAIN_OK);
    double total = 0;
    for (double x : c) total += x;
    const double mean = expected * double(n);
    EXPECT_NEAR(total, mean, 6.0 * std::sqrt(mean));
  }
  {
    std::vector<double> u(n), v(n), w(n);
    entrain_options o;
    entrain_options_init(&o);
    o.transform = ENTRAIN_TRANSFORM_FAST;
    entrain_batch b{n, 1, 0, 1, 0};
    size_t bad = 1;
    ASSERT_EQ(entrain_sample_launch(s_, 1, &o, 2, 2, &b, {&us, 0, 0}, {&d, 0, 0}, {u.data(), 1, 0},
                                    {v.data(), 1, 0}, {w.data(), 1, 0}, &bad, nullptr),
              ENTRAIN_OK);
    EXPECT_EQ(bad, 0u);
    double mean = 0;
    size_t nonfinite = 0;
    for (size_t i = 0; i < n; ++i) {
      const double sp = std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]);
      nonfinite += !std::isfinite(sp);
      mean += sp;
    }
    EXPECT_EQ(nonfinite, 0u);
    mean /= double(n);
    // Table 3 snow: mean speed 0.13 + 0.95 u*, std 0.21 of it.
    EXPECT_NEAR(mean, 0.13 + 0.95 * us, 5.0 * 0.21 * 0.4625 / std::sqrt(double(n)));
  }
}

}  // namespace


// The tabulated forms far outside their nodes (a threshold table and a power table, d 200-600 um,
// F_phi 0-50 G): at diameters from 1e-300 m to 0.1 m and bonds up to 1e300 G the threshold is
// finite, positive and grows with the bond, or the call says it is not finite; the counts with
// the scheme's own threshold are finite or NaN and counted; nothing escapes as Inf.
TEST(HardTables, ThresholdAndCountsFarOutsideTheNodes) {
  std::ifstream f(ENTRAIN_SOURCE_DIR "/tests/runtime/data/forms-v2-threshold-table.json", std::ios::binary);
  std::stringstream text;
  text << f.rdbuf();
  entrain_scheme* s = nullptr;
  ASSERT_EQ(entrain_scheme_load_buffer(text.str().data(), text.str().size(), &s, nullptr), ENTRAIN_OK);
  const std::vector<double> ds = {1e-300, 1e-12, 1e-6, 2e-4, 4.5e-4, 6e-4, 1e-2, 0.1};
  const std::vector<double> fs = {0.0, std::numeric_limits<double>::denorm_min(), 1e-9, 7.0, 50.0, 1e3, 1e6, 1e300};
  for (double d : ds) {
    double last = 0.0;
    for (double F : fs) {
      double ut = 0.0;
      entrain_error e{};
      const entrain_status st = entrain_threshold(s, 0, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F, nullptr, &ut, &e);
      if (st == ENTRAIN_OK) {
        EXPECT_TRUE(std::isfinite(ut) && ut > 0.0) << d << " m, " << F << " G: " << ut;
        EXPECT_GE(ut, last) << d << " m, " << F << " G";
        last = ut;
      } else {
        EXPECT_EQ(st, ENTRAIN_ERR_INVALID_ARGUMENT) << d << " m, " << F << " G";
        EXPECT_TRUE(std::isnan(ut));
        EXPECT_NE(std::string(e.message).find("not finite"), std::string::npos) << e.message;
      }
    }
  }
  const size_t n = ds.size();
  std::vector<double> us(n, 1.0), c(n), m(n);
  const double area = 1e-4;
  entrain_batch b{n, 1, 0, 1, 0};
  size_t bad = 0;
  const entrain_status st = entrain_sample_counts(s, 0, nullptr, 1, 1, &b, {us.data(), 1, 0}, {ds.data(), 1, 0},
                                                  {nullptr, 0, 0}, {&area, 0, 0}, 1e-3, {c.data(), 1, 0},
                                                  {m.data(), 1, 0}, &bad, nullptr);
  EXPECT_EQ(st, bad ? ENTRAIN_BAD_ELEMENTS : ENTRAIN_OK);
  size_t nan = 0;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_TRUE((std::isfinite(c[i]) && c[i] >= 0.0) || std::isnan(c[i])) << ds[i] << ": " << c[i];
    EXPECT_FALSE(std::isinf(m[i])) << ds[i];
    nan += std::isnan(c[i]);
  }
  EXPECT_EQ(nan, bad);
  EXPECT_TRUE(std::isfinite(c[3]) && std::isfinite(c[4]));  // at and between the nodes
  entrain_scheme_free(s);
}
