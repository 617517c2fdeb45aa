// Analytic checks of the seed's fluid pieces (Eq. 6-10): relaxation time, Clift drag, wind,
// exposure, point of action and torque, lift and shading options.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "dem/fluid/aero.hpp"
#include "dem/fluid/air.hpp"
#include "dem/fluid/exposure.hpp"
#include "dem/fluid/wind.hpp"

using namespace entrain::dem::fluid;

namespace {
constexpr double kSandDensity = 2650.0;
constexpr double kD = 200e-6;
constexpr double kG = 9.8;
double sphere_mass(double d, double rho) { return M_PI / 6.0 * d * d * d * rho; }

GrainKinematics sand_grain_at(double z) {
  GrainKinematics g;
  g.position_m = {0.0, 0.0, z};
  g.radius_m = 0.5 * kD;
  g.density_kg_m3 = kSandDensity;
  g.mass_kg = sphere_mass(kD, kSandDensity);
  return g;
}

// Terminal speed solved independently: v = g T_p / f(Re(v)), by bisection.
double terminal_speed_bisect(double tp) {
  double lo = 0.0, hi = 20.0;
  for (int i = 0; i < 200; ++i) {
    const double v = 0.5 * (lo + hi);
    const double re = kD * v / 1.5e-5;
    const double f = re < 1.0 ? 1.0 : 1.0 + 0.15 * std::pow(re, 0.687);
    (v * f / tp > kG ? hi : lo) = v;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TEST(RelaxationTime, SandAt200umIsComputedNotTheSeedsOneHundredth) {
  // rho_p d^2 / (18 rho_f nu) = 2650 * 4e-8 / (18 * 1.225 * 1.5e-5) = 0.32048 s
  EXPECT_NEAR(relaxation_time_s(kSandDensity, kD, Air{}), 0.320483749, 1e-8);
  EXPECT_NEAR(relaxation_time_s(910.0, kD, Air{}), 0.110052910, 1e-8);
}

TEST(Clift, FactorOnBothSidesOfReOne) {
  EXPECT_DOUBLE_EQ(clift_factor(0.0), 1.0);
  EXPECT_DOUBLE_EQ(clift_factor(0.999), 1.0);
  EXPECT_NEAR(clift_factor(1.0), 1.15, 1e-12);
  EXPECT_NEAR(clift_factor(10.0), 1.7296108085, 1e-9);
  EXPECT_NEAR(clift_factor(100.0), 4.5488795462, 1e-9);
}

TEST(Drag, IsolatedGrainInUniformFlowMatchesEq7and8) {
  const Air air;
  const auto wind = WindProfile::table({0.0, 1.0}, {3.0, 3.0});  // uniform 3 m/s
  GrainKinematics g = sand_grain_at(0.01);
  g.velocity_m_s = {0.5, 0.2, -0.1};
  const AeroForce f = aero_force(g, 0.0, 0.0, wind, air, AeroOptions{});
  const double vr[3] = {2.5, -0.2, 0.1};
  const double speed = std::sqrt(2.5 * 2.5 + 0.04 + 0.01);
  const double re = kD * speed / 1.5e-5;
  const double fcl = 1.0 + 0.15 * std::pow(re, 0.687);
  const double tp = 2650.0 * kD * kD / (18.0 * 1.225 * 1.5e-5);
  EXPECT_DOUBLE_EQ(f.exposure, 1.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(f.force_N[k], g.mass_kg * vr[k] / tp * fcl, 1e-12 * g.mass_kg);
  // Fully exposed: the point of action is the centre, no torque.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.torque_N_m[k], 0.0, 1e-20);
}

TEST(Drag, StokesRelaxationToTheWindSpeed) {
  // Re_p < 1 all along: v(t) = U (1 - exp(-t/T_p)).
  const Air air;
  const double U = 0.05;  // Re_p = 0.67 at rest
  const auto wind = WindProfile::table({0.0, 1.0}, {U, U});
  GrainKinematics g = sand_grain_at(0.01);
  const double tp = relaxation_time_s(kSandDensity, kD, air);
  const double dt = 1e-4, t_end = 0.5;
  for (double t = 0.0; t < t_end - 0.5 * dt; t += dt) {  // midpoint rule
    const AeroForce f1 = aero_force(g, 0.0, 0.0, wind, air, AeroOptions{});
    GrainKinematics h = g;
    h.velocity_m_s[0] += 0.5 * dt * f1.force_N[0] / g.mass_kg;
    const AeroForce f2 = aero_force(h, 0.0, 0.0, wind, air, AeroOptions{});
    g.velocity_m_s[0] += dt * f2.force_N[0] / g.mass_kg;
  }
  EXPECT_NEAR(g.velocity_m_s[0], U * (1.0 - std::exp(-t_end / tp)), 1e-6 * U);
}

TEST(Drag, TerminalFallSpeedOfSandIntegrated) {
  const Air air;
  const auto calm = WindProfile::log_law(0.0, kD / 30.0);
  GrainKinematics g = sand_grain_at(1.0);
  const double tp = relaxation_time_s(kSandDensity, kD, air);
  const double dt = 1e-4;
  for (int i = 0; i < 30000; ++i) {  // 3 s, about 20 relaxation times at the terminal Re
    const AeroForce f1 = aero_force(g, -1e9, -1e9, calm, air, AeroOptions{});
    GrainKinematics h = g;
    h.velocity_m_s[2] += 0.5 * dt * (f1.force_N[2] / g.mass_kg - kG);
    const AeroForce f2 = aero_force(h, -1e9, -1e9, calm, air, AeroOptions{});
    g.velocity_m_s[2] += dt * (f2.force_N[2] / g.mass_kg - kG);
  }
  const double vt = terminal_speed_bisect(tp);
  EXPECT_NEAR(vt, 1.459097, 1e-5);  // reference value, data
  EXPECT_NEAR(-g.velocity_m_s[2], vt, 1e-4 * vt);
  EXPECT_LT(vt, kG * tp);  // Clift's f makes it slower than the Stokes g T_p = 3.14 m/s
}

TEST(Wind, LogLawEq10ZeroAtAndBelowZ0) {
  const double z0 = kD / 30.0;
  const auto w = WindProfile::log_law(0.3, z0, 0.4);
  EXPECT_DOUBLE_EQ(w.u_x(z0), 0.0);
  EXPECT_DOUBLE_EQ(w.u_x(0.5 * z0), 0.0);
  EXPECT_DOUBLE_EQ(w.u_x(-kD), 0.0);
  EXPECT_NEAR(w.u_x(std::exp(1.0) * z0), 0.3 / 0.4, 1e-12);
  EXPECT_NEAR(w.u_x(kD), 0.3 / 0.4 * std::log(30.0), 1e-12);  // 2.551 m/s one d above H_bed
  EXPECT_NEAR(w.at_u_star(0.6, 0.3).u_x(kD), 2.0 * w.u_x(kD), 1e-12);
}

TEST(Wind, TableInterpolatesAndValidates) {
  const auto w = WindProfile::table({1e-4, 1e-3, 1e-2}, {1.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(w.u_x(-1e-5), 0.0);
  EXPECT_DOUBLE_EQ(w.u_x(5e-5), 1.0);
  EXPECT_NEAR(w.u_x(5.5e-4), 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(w.u_x(1.0), 4.0);
  EXPECT_THROW(WindProfile::table({1e-3, 1e-4}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(WindProfile::table({1e-3}, {1.0}), std::invalid_argument);
  EXPECT_THROW(WindProfile::table({0.0, 1e-3}, {1.0, -2.0}), std::invalid_argument);
  EXPECT_THROW(WindProfile::log_law(-0.1, 1e-5), std::invalid_argument);
  EXPECT_THROW(WindProfile::log_law(0.1, 0.0), std::invalid_argument);
  try {
    WindProfile::log_law(0.1, -1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("z0_m"), std::string::npos);
  }
}

TEST(Exposure, SegmentFractionAtSeveralCutHeights) {
  // (cut - centre)/r and the analytic circular-segment share above the cut (reference data).
  const std::vector<std::pair<double, double>> ref = {
      {-1.0, 1.0},          {-0.75, 0.9278531936}, {-0.5, 0.8044988905}, {-0.25, 0.6574811788},
      {0.0, 0.5},           {0.25, 0.3425188212},  {0.5, 0.1955011095},  {0.75, 0.0721468064},
      {0.9, 0.0186930367},  {1.0, 0.0}};
  const double r = 1e-4, zc = 3e-3;
  for (const auto& [s, frac] : ref) {
    const Exposure e = exposure(zc, r, zc + s * r);
    EXPECT_NEAR(e.fraction, frac, 1e-9) << "s/r = " << s;
    // Independent check: midpoint-rule area of the disc above the cut.
    const int n = 20000;
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
      const double z = -r + (i + 0.5) * 2.0 * r / n;
      if (z > s * r) area += 2.0 * std::sqrt(r * r - z * z) * 2.0 * r / n;
    }
    EXPECT_NEAR(e.fraction, area / (M_PI * r * r), 2e-4) << "s/r = " << s;
  }
  EXPECT_DOUBLE_EQ(exposure(zc, r, zc - 2.0 * r).fraction, 1.0);
  EXPECT_DOUBLE_EQ(exposure(zc, r, zc + 2.0 * r).fraction, 0.0);
}

TEST(Exposure, PointOfActionAtMidHeightOfExposedPartAndTorque) {
  const double r = 1e-4, zc = 2e-3;
  const Exposure half = exposure(zc, r, zc);
  EXPECT_NEAR(half.z_action_m, zc + 0.5 * r, 1e-15);
  const Exposure quarter = exposure(zc, r, zc + 0.5 * r);
  EXPECT_NEAR(quarter.z_action_m, zc + 0.75 * r, 1e-15);
  const Exposure full = exposure(zc, r, zc - 3.0 * r);
  EXPECT_NEAR(full.z_action_m, zc, 1e-15);
  EXPECT_NEAR(exposure(zc, r, zc - 0.5 * r).z_action_m, zc + 0.25 * r, 1e-15);

  // Torque of the off-centre drag: arm (0, 0, z_act - z_c), a +x drag turns the grain about +y.
  const auto wind = WindProfile::log_law(0.4, kD / 30.0);
  GrainKinematics g = sand_grain_at(1e-3);
  const double h_bed = 1e-3;  // cut through the centre
  const AeroForce f = aero_force(g, h_bed, h_bed, wind, Air{}, AeroOptions{});
  EXPECT_NEAR(f.exposure, 0.5, 1e-12);
  EXPECT_NEAR(f.z_action_m, 1e-3 + 0.5e-4, 1e-15);
  EXPECT_GT(f.force_N[0], 0.0);
  EXPECT_NEAR(f.torque_N_m[1], 0.5e-4 * f.force_N[0], 1e-12 * std::fabs(f.torque_N_m[1]));
  EXPECT_DOUBLE_EQ(f.torque_N_m[2], 0.0);
  // The wind is taken at the point of action above H_bed: z = r/2 = 1.5 z0 -> u = u*/k ln 1.5.
  const double u = 0.4 / 0.4 * std::log(0.5e-4 / (kD / 30.0));
  const double tp = relaxation_time_s(kSandDensity, kD, Air{});
  const double re = kD * u / 1.5e-5;
  EXPECT_NEAR(f.force_N[0], 0.5 * g.mass_kg * u / tp * clift_factor(re), 1e-12 * f.force_N[0]);
}

TEST(Drag, GrainBelowTheBedFeelsNothing) {
  const auto wind = WindProfile::log_law(1.0, kD / 30.0);
  GrainKinematics g = sand_grain_at(1e-3);
  const AeroForce f = aero_force(g, 1e-3 + 1e-4, 1e-3 + 1e-4, wind, Air{}, AeroOptions{});
  EXPECT_EQ(f.exposure, 0.0);
  EXPECT_EQ(f.force_N[0], 0.0);
  EXPECT_EQ(f.torque_N_m[1], 0.0);
}

TEST(Lift, OffByDefaultUpwardInShearWhenOn) {
  const auto wind = WindProfile::log_law(0.5, kD / 30.0);
  GrainKinematics g = sand_grain_at(1e-3);
  AeroOptions on;
  on.lift = true;
  const AeroForce off = aero_force(g, 1e-3, 1e-3, wind, Air{}, AeroOptions{});
  const AeroForce with = aero_force(g, 1e-3, 1e-3, wind, Air{}, on);
  EXPECT_EQ(off.force_N[2], 0.0);
  // C_L 0.5 rho A_e (u_top^2 - u_low^2), u_low = 0 at the cut (z = 0 < z0).
  const double ut = 0.5 / 0.4 * std::log(1e-4 / (kD / 30.0));
  const double expect = 0.2 * 0.5 * 1.225 * 0.5 * M_PI * 1e-8 * ut * ut;
  EXPECT_NEAR(with.force_N[2], expect, 1e-9 * expect);
  EXPECT_DOUBLE_EQ(with.force_N[0], off.force_N[0]);
}

TEST(Shading, OnlyAnUpstreamGrainInLineShelters) {
  const double r = 1e-4, h = 1e-3, L = 40 * kD;
  // grain 0 upstream and tall; 1 right behind it; 2 beside 0 (lateral offset 2r); 3 upstream of 0.
  const std::vector<double> x = {1e-3, 1e-3 + 2 * r, 1e-3, 1e-3 - 2 * r};
  const std::vector<double> y = {1e-3, 1e-3, 1e-3 + 2 * r, 1e-3};
  const std::vector<double> z = {h + r, h, h, h};
  const std::vector<double> rr(4, r);
  const auto cut = shaded_cut_heights(x, y, z, rr, L, 20 * kD, h, 0.3);
  EXPECT_NEAR(cut[1], h + 2 * r - 0.3 * 2 * r, 1e-15);
  EXPECT_DOUBLE_EQ(cut[2], h);
  EXPECT_DOUBLE_EQ(cut[3], h);  // nothing upstream of it
  EXPECT_DOUBLE_EQ(cut[0], h + r - 0.3 * 2 * r);  // 3 is upstream of 0 and its top is h + r
  // Periodic in x: a grain just across the upstream boundary shelters too.
  const auto wrap = shaded_cut_heights({0.5 * r, L - 0.5 * r}, {1e-3, 1e-3}, {h + r, h + r},
                                       {r, r}, L, 20 * kD, h, 0.3);
  EXPECT_NEAR(wrap[0], h + 2 * r - 0.3 * r, 1e-15);
}
