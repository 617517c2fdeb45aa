// The published threshold laws of the report's Fig. 2 against their own definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "calibrate/fit/published_thresholds.hpp"

namespace cal = entrain::cal;

namespace {
const cal::ThresholdAir kAir{};
constexpr double kSand = 2650.0;
}  // namespace

TEST(PublishedThresholds, BagnoldIsTheSquareRootLawWithA01) {
  const double d = 200e-6;
  const double expect = 0.1 * std::sqrt((kSand - kAir.density_kg_m3) * kAir.gravity_m_s2 * d / kAir.density_kg_m3);
  EXPECT_DOUBLE_EQ(cal::bagnold_1941_threshold_m_s(d, kSand, kAir), expect);
  // d^0.5: four times the diameter, twice the threshold.
  EXPECT_NEAR(cal::bagnold_1941_threshold_m_s(4 * d, kSand, kAir) / expect, 2.0, 1e-12);
}

TEST(PublishedThresholds, IversenWhiteSolvesItsOwnEquation) {
  for (double d : {100e-6, 200e-6, 400e-6, 600e-6, 2000e-6}) {
    const double u = cal::iversen_white_1982_threshold_m_s(d, kSand, kAir);
    ASSERT_GT(u, 0.0) << d;
    const double re = u * d / kAir.kinematic_viscosity_m2_s;
    const double k = std::sqrt(1.0 + 6e-7 / (kSand * kAir.gravity_m_s2 * std::pow(d, 2.5)));
    const double a = re <= 10.0 ? 0.129 * k / std::sqrt(1.928 * std::pow(re, 0.092) - 1.0)
                                : 0.120 * k * (1.0 - 0.0858 * std::exp(-0.0617 * (re - 10.0)));
    EXPECT_NEAR(u, a * std::sqrt(kSand * kAir.gravity_m_s2 * d / kAir.density_kg_m3), 1e-10 * u) << d;
  }
}

TEST(PublishedThresholds, IversenWhiteBranchesMeetAtReynolds10) {
  // The two branches of A (K = 1) meet at Re*t = 10 to 1e-3: a check on the coefficients.
  const double low = 0.129 / std::sqrt(1.928 * std::pow(10.0, 0.092) - 1.0);
  const double high = 0.120 * (1.0 - 0.0858);
  EXPECT_NEAR(low / high, 1.0, 1e-3);
}

TEST(PublishedThresholds, ShaoLuHasItsMinimumWhereWeightMeetsCohesion) {
  // d u*t^2 / dd = 0 at rho_p g d^2 = gamma.
  const double d_min = std::sqrt(3e-4 / (kSand * kAir.gravity_m_s2));
  const double at = cal::shao_lu_2000_threshold_m_s(d_min, kSand, kAir);
  EXPECT_LT(at, cal::shao_lu_2000_threshold_m_s(0.8 * d_min, kSand, kAir));
  EXPECT_LT(at, cal::shao_lu_2000_threshold_m_s(1.25 * d_min, kSand, kAir));
  EXPECT_NEAR(at * at, 0.0123 * 2.0 * kSand * kAir.gravity_m_s2 * d_min / kAir.density_kg_m3, 1e-12);
}

TEST(PublishedThresholds, AllThreeAgreeWithinAThirdForMediumSand) {
  // The three fits describe the same wind-tunnel data: at 200-600 um they agree within ~30%.
  for (double d : {200e-6, 300e-6, 400e-6, 600e-6}) {
    const double b = cal::bagnold_1941_threshold_m_s(d, kSand, kAir);
    for (const auto& c : cal::published_thresholds()) {
      const double u = c.threshold_m_s(d, kSand, kAir);
      EXPECT_GT(u / b, 0.75) << c.key << " " << d;
      EXPECT_LT(u / b, 1.33) << c.key << " " << d;
    }
  }
}
