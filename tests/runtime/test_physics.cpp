// Threshold (seed Eq. 12), rate (Eq. 13) and expected count against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "common/constants.hpp"
#include "entrain/entrain.h"

namespace {

using entrain::common::kPi;

class Physics : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(entrain_scheme_load_default(&s_, nullptr), ENTRAIN_OK); }
  void TearDown() override { entrain_scheme_free(s_); }
  double ut(int m, double d, int kind = 0, double v = 0, const entrain_constants* c = nullptr) {
    double r = -1;
    entrain_error e{};
    EXPECT_EQ(entrain_threshold(s_, m, d, kind, v, c, &r, &e), ENTRAIN_OK) << e.message;
    return r;
  }
  entrain_scheme* s_ = nullptr;
  const int sand = 0, snow = 1;
};

// Reference values computed by hand (Python, double precision) from Eq. 12 with Table 1:
// A_N = 0.111, rho_f = 1.225, g = 9.8; F_phi = 50 G, G = rho_p (pi/6) d^3 g, gamma = F_phi / d.
struct ThresholdCase {
  int material;
  double d_m, u_t_cohesionless, u_t_50G;
};
const ThresholdCase kThreshold[] = {
    {0, 200e-6, 0.22851015478529613, 1.1915889055538778},
    {0, 300e-6, 0.2798666401341896, 1.459392400884228},
    {0, 400e-6, 0.323162160037341, 1.685161191007607},
    {0, 600e-6, 0.3957911981335613, 2.0638925261547083},
    {1, 200e-6, 0.1338477748787779, 0.698259974701311},
    {1, 300e-6, 0.16392937582995915, 0.8551903229134513},
    {1, 400e-6, 0.1892893385270285, 0.9874887262848882},
    {1, 600e-6, 0.23183114657008447, 1.2094217530744296},
};

TEST_F(Physics, ThresholdMatchesHandValues) {
  for (const auto& c : kThreshold) {
    EXPECT_NEAR(ut(c.material, c.d_m), c.u_t_cohesionless, 1e-14 * c.u_t_cohesionless) << c.d_m;
    EXPECT_NEAR(ut(c.material, c.d_m, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 50.0), c.u_t_50G,
                1e-14 * c.u_t_50G)
        << c.d_m;
  }
}

TEST_F(Physics, CohesionKindsAgree) {
  const double d = 300e-6, rho = 910.0, g = 9.8;
  const double G = rho * kPi / 6.0 * d * d * d * g;
  const double a = ut(snow, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 20.0);
  EXPECT_NEAR(ut(snow, d, ENTRAIN_COHESION_F_PHI_N, 20.0 * G), a, 1e-14 * a);
  EXPECT_NEAR(ut(snow, d, ENTRAIN_COHESION_GAMMA_N_M, 20.0 * G / d), a, 1e-14 * a);
  EXPECT_GT(a, ut(snow, d));  // cohesion raises the threshold
  EXPECT_DOUBLE_EQ(ut(snow, d, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 0.0), ut(snow, d));
}

// The exact bits of thresholds with a weight-based cohesion, as the runtime has always computed
// them: the grain weight is evaluated as rho_p (pi / 6) d d d g (src/physics.hpp); another
// order of the same product moves the last bit for about half of all inputs.
TEST_F(Physics, WeightCohesionThresholdBitsAreStable) {
  struct Pinned {
    int material;
    double d_m, u_t;
  };
  const Pinned pinned[] = {
      {0, 0x1.3a92a30553261p-13, 0x1.cc5dbc62b7e2fp-1}, {0, 0x1.a36e2eb1c432dp-13, 0x1.09cae2d9d07d7p+0},
      {0, 0x1.450efdc9c4da9p-12, 0x1.4ae8b5c77c61ep+0}, {0, 0x1.f212d77318fc5p-12, 0x1.999d21495041bp+0},
      {1, 0x1.3a92a30553261p-13, 0x1.0dc4d53387beep-1}, {1, 0x1.a36e2eb1c432dp-13, 0x1.378094b19fd3ep-1},
      {1, 0x1.450efdc9c4da9p-12, 0x1.83d133d646ecp-1},  {1, 0x1.f212d77318fc5p-12, 0x1.e00ea716ba647p-1},
  };
  for (const Pinned& p : pinned)
    EXPECT_EQ(ut(p.material, p.d_m, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 37.5), p.u_t) << p.material << " " << p.d_m;
}

TEST_F(Physics, HostConstantsAreUsed) {
  const entrain_constants c{9.81, 1.0, 1.4e-5};
  const double d = 250e-6;
  const double hand = 0.111 * std::sqrt((2650.0 - 1.0) / 1.0 * 9.81 * d);
  EXPECT_NEAR(ut(sand, d, 0, 0, &c), hand, 1e-14 * hand);
  const entrain_constants bad{9.81, -1.0, 1.4e-5};
  double r = 0;
  entrain_error e{};
  EXPECT_EQ(entrain_threshold(s_, sand, d, 0, 0, &bad, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("air_density_kg_m3"), std::string::npos);
}

TEST_F(Physics, SquaredFormGivesTheSameThreshold) {
  std::ifstream f(ENTRAIN_SOURCE_DIR "/schemes/jia-wang-table3.json");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string t = ss.str();
  const std::string from = "{ \"form\": \"sqrt\", \"value\": 0.111 }";
  const std::string to = "{ \"form\": \"squared\", \"value\": 0.012321 }";
  t.replace(t.find(from), from.size(), to);
  entrain_scheme* q = nullptr;
  ASSERT_EQ(entrain_scheme_load_buffer(t.data(), t.size(), &q, nullptr), ENTRAIN_OK);
  double a = 0;
  ASSERT_EQ(entrain_threshold(q, sand, 2e-4, 0, 0, nullptr, &a, nullptr), ENTRAIN_OK);
  EXPECT_NEAR(a, kThreshold[0].u_t_cohesionless, 1e-15);
  entrain_scheme_free(q);
}

TEST_F(Physics, RateMatchesHandValues) {
  // Eq. 13: xi u* (1 - u*t^2/u*^2) d^-3, xi = 1e-2, sand 200 um, u* = 0.5 m/s.
  const double ut0 = kThreshold[0].u_t_cohesionless;
  double r = 0;
  ASSERT_EQ(entrain_rate(s_, sand, 2e-4, 0.5, ut0, &r, nullptr), ENTRAIN_OK);
  EXPECT_NEAR(r, 494457772.8999999, 1e-13 * r);
  // u* = 2 u*t: xi * 2 u*t * 3/4 / d^3.
  ASSERT_EQ(entrain_rate(s_, snow, 4e-4, 0.4, 0.2, &r, nullptr), ENTRAIN_OK);
  EXPECT_NEAR(r, 1e-2 * 0.4 * 0.75 / 6.4e-11, 1e-13 * r);
}

TEST_F(Physics, RateZeroAtAndBelowThresholdAndContinuous) {
  const double d = 2e-4, t = 0.25, xi = 1e-2;
  double r = -1;
  for (double u : {0.0, 0.1, 0.2499999, t}) {
    ASSERT_EQ(entrain_rate(s_, sand, d, u, t, &r, nullptr), ENTRAIN_OK);
    EXPECT_EQ(r, 0.0) << u;
  }
  // Just above: N_e ~ 2 xi (u* - u*t) / d^3, so it tends to 0 continuously (no jump).
  for (double h : {1e-3, 1e-6, 1e-9, 1e-12}) {
    const double u = t + h, hh = u - t;  // hh: the step actually taken (exact, Sterbenz)
    ASSERT_EQ(entrain_rate(s_, sand, d, u, t, &r, nullptr), ENTRAIN_OK);
    const double slope = 2.0 * xi / (d * d * d);
    EXPECT_NEAR(r, slope * hh * (1.0 + hh / (2 * t)) / (1.0 + hh / t), 1e-9 * slope * hh) << h;
    EXPECT_GT(r, 0.0);
  }
}

TEST_F(Physics, ExpectedCount) {
  double n = 0, r = 0;
  ASSERT_EQ(entrain_rate(s_, snow, 3e-4, 0.6, 0.2, &r, nullptr), ENTRAIN_OK);
  ASSERT_EQ(entrain_expected_count(s_, snow, 3e-4, 0.6, 0.2, 0.01, 1e-3, &n, nullptr), ENTRAIN_OK);
  EXPECT_DOUBLE_EQ(n, r * 0.01 * 1e-3);
  ASSERT_EQ(entrain_expected_count(s_, snow, 3e-4, 0.1, 0.2, 0.01, 1e-3, &n, nullptr), ENTRAIN_OK);
  EXPECT_EQ(n, 0.0);
}

TEST_F(Physics, BadArgumentsNameTheField) {
  double r = 0;
  entrain_error e{};
  struct Bad {
    double d, u, t;
    const char* field;
  };
  for (const Bad& b : {Bad{-1e-4, 0.5, 0.2, "diameter_m"}, Bad{0.0, 0.5, 0.2, "diameter_m"},
                       Bad{2e-4, NAN, 0.2, "u_star_m_s"}, Bad{2e-4, -0.5, 0.2, "u_star_m_s"},
                       Bad{2e-4, 0.5, INFINITY, "u_star_t_m_s"}}) {
    EXPECT_EQ(entrain_rate(s_, sand, b.d, b.u, b.t, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.message).find(b.field), std::string::npos) << e.message;
    EXPECT_TRUE(std::isnan(r));
  }
  EXPECT_EQ(entrain_threshold(s_, sand, NAN, 0, 0, nullptr, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_threshold(s_, sand, 2e-4, 9, 0, nullptr, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_threshold(s_, sand, 2e-4, 1, -3, nullptr, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(entrain_threshold(nullptr, sand, 2e-4, 0, 0, nullptr, &r, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_threshold(s_, sand, 2e-4, 0, 0, nullptr, nullptr, &e), ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_expected_count(s_, sand, 2e-4, 0.5, 0.2, -1.0, 1e-3, &r, &e), ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("area_m2"), std::string::npos);
}

}  // namespace
