// The contact law's functions (dem/contact/) on their own: the coefficients from the material
// and the partners, minimum image, pair geometry, history rotation, the Coulomb cap, the bond
// test, and the wall as the law's partner at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem/contact/law.hpp"

namespace entrain::dem::contact {
namespace {

double norm3(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

TEST(ContactLaw, CoefficientsFromMaterialAndPartners) {
  const LawConstants law = law_constants(0.2, 3.0, 0.1, 0.5);
  EXPECT_DOUBLE_EQ(law.two_bn, 0.4);
  EXPECT_DOUBLE_EQ(law.inv_kstar, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(law.two_bs_sqrt, 0.2 * std::sqrt(1.0 / 3.0));
  EXPECT_DOUBLE_EQ(law.mu, 0.5);
  const double r = 1e-4, m = 1e-8, E = 1e6;
  // Equal grains: the pair's k_n is each grain's pi d E / 4, the wall's; m_eff = m / 2 vs m.
  const ContactStiffness pair = pair_stiffness(r, r, m, m, E);
  const ContactStiffness wall = wall_stiffness(r, m, E);
  EXPECT_DOUBLE_EQ(pair.kn, wall.kn);
  EXPECT_DOUBLE_EQ(wall.kn, kPi * 2 * r * E / 4);
  EXPECT_DOUBLE_EQ(pair.sq, std::sqrt(0.5 * m * pair.kn));
  EXPECT_DOUBLE_EQ(wall.sq, std::sqrt(m * wall.kn));
  // c_n = 2 beta_n sqrt(m_eff k_n), k_s = k_n / kappa*, c_s = 2 beta_s sqrt(m_eff k_s).
  const Coefficients c = coefficients(law, pair.kn, pair.sq);
  EXPECT_DOUBLE_EQ(c.kn, pair.kn);
  EXPECT_DOUBLE_EQ(c.cn, 0.4 * std::sqrt(0.5 * m * pair.kn));
  EXPECT_DOUBLE_EQ(c.ks, pair.kn / 3.0);
  EXPECT_NEAR(c.cs, 0.2 * std::sqrt(0.5 * m * c.ks), 1e-15 * c.cs);
  EXPECT_DOUBLE_EQ(normal_force(c.kn, c.cn, 1e-6, -0.01), c.kn * 1e-6 - c.cn * 0.01);
  EXPECT_DOUBLE_EQ(normal_velocity(1, 2, 3, 0, 0.6, 0.8), 3.6);
}

TEST(ContactLaw, MinimumImage) {
  const double L = 2.0, inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(minimum_image(0.5, L, 1.0), 0.5);
  EXPECT_EQ(minimum_image(1.5, L, 1.0), -0.5);
  EXPECT_EQ(minimum_image(-1.5, L, 1.0), 0.5);
  EXPECT_EQ(minimum_image(1.5, L, inf), 1.5);  // not periodic
  for (double d : {-2.9, -1.2, -0.3, 0.0, 0.7, 1.1, 2.8})
    EXPECT_DOUBLE_EQ(minimum_image(d, L, 1.0), nearest_image(d, L)) << d;
  EXPECT_DOUBLE_EQ(nearest_image(7.5, L), -0.5);  // any number of periods away
  EXPECT_TRUE(touching(0.99, 0.5, 0.5));
  EXPECT_FALSE(touching(1.0, 0.5, 0.5));
}

TEST(ContactLaw, PairGeometry) {
  const PairContact c = pair_contact(0.0, 0.6, 0.8, 1.0, 0.5, 0.75);
  EXPECT_DOUBLE_EQ(c.ny, 0.6);
  EXPECT_DOUBLE_EQ(c.nz, 0.8);
  EXPECT_DOUBLE_EQ(c.delta, 0.25);
  EXPECT_DOUBLE_EQ(c.ai, 0.375);  // the contact point halves the overlap
  EXPECT_DOUBLE_EQ(c.aj, 0.625);
  const PairContact same = pair_contact(0.0, 0.0, 0.0, 0.0, 0.5, 0.5);  // coincident centres
  EXPECT_EQ(same.nx, 0.0);
  EXPECT_EQ(same.ny, 0.0);
  EXPECT_EQ(same.nz, 1.0);
  EXPECT_EQ(same.delta, 1.0);
  // Force on i and its torque direction n x F_t, perpendicular to n.
  double Fx, Fy, Fz, cx, cy, cz;
  force_on_i(2.0, 0.0, 0.6, 0.8, 0.1, 0.2, -0.15, Fx, Fy, Fz);
  EXPECT_DOUBLE_EQ(Fx, 0.1);
  EXPECT_DOUBLE_EQ(Fy, -1.2 + 0.2);
  EXPECT_DOUBLE_EQ(Fz, -1.6 - 0.15);
  torque_direction(0.0, 0.6, 0.8, 0.1, 0.2, -0.15, cx, cy, cz);
  EXPECT_NEAR(0.6 * cy + 0.8 * cz, 0.0, 1e-16);
}

TEST(ContactLaw, RotateHistoryKeepsLengthAndLeavesThePlane) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    double nx = g(rng), ny = g(rng), nz = g(rng);
    const double nn = norm3(nx, ny, nz);
    nx /= nn, ny /= nn, nz /= nn;
    // A history nearly in the plane (the usual step) or far out of it.
    const double tilt = k % 2 ? 1e-4 : 0.5;
    double hx = g(rng), hy = g(rng), hz = g(rng);
    const double hn0 = hx * nx + hy * ny + hz * nz;
    hx -= (1.0 - tilt) * hn0 * nx, hy -= (1.0 - tilt) * hn0 * ny, hz -= (1.0 - tilt) * hn0 * nz;
    const double len = norm3(hx, hy, hz);
    rotate_history(hx, hy, hz, nx, ny, nz);
    EXPECT_NEAR(norm3(hx, hy, hz), len, 1e-12 * len);
    EXPECT_NEAR(hx * nx + hy * ny + hz * nz, 0.0, 1e-12 * len);
  }
  double hx = 1.0, hy = 2.0, hz = 0.0;  // already in the plane: untouched, bit for bit
  rotate_history(hx, hy, hz, 0.0, 0.0, 1.0);
  EXPECT_EQ(hx, 1.0);
  EXPECT_EQ(hy, 2.0);
  hx = 0.0, hy = 0.0, hz = 3.0;  // along n: nothing lies in the plane
  rotate_history(hx, hy, hz, 0.0, 0.0, 1.0);
  EXPECT_EQ(norm3(hx, hy, hz), 0.0);
}

TEST(ContactLaw, CoulombCapBoundsForceAndSpring) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const double ks = 50.0, cs = 0.3;
  int slid = 0;
  for (int k = 0; k < 1000; ++k) {
    double hx = 0.01 * g(rng), hy = 0.01 * g(rng), hz = 0.01 * g(rng);
    const double vx = g(rng), vy = g(rng), vz = g(rng);
    const double cap = std::fabs(g(rng));
    double sx, sy, sz;  // the trial force
    spring_force(ks, cs, hx, hy, hz, vx, vy, vz, sx, sy, sz);
    const double h0x = hx, h0y = hy, h0z = hz;
    double fx, fy, fz;
    const bool slide = tangential_force(ks, cs, cap, hx, hy, hz, vx, vy, vz, fx, fy, fz);
    EXPECT_EQ(slide, norm3(sx, sy, sz) > cap);
    if (slide) {
      ++slid;
      EXPECT_NEAR(norm3(fx, fy, fz), cap, 1e-12 * cap);
      EXPECT_NEAR(fx * sy - fy * sx, 0.0, 1e-12 * norm3(sx, sy, sz) * cap);  // same direction
      EXPECT_LE(ks * norm3(hx, hy, hz), cap * (1.0 + 1e-12));
      EXPECT_LE(norm3(hx, hy, hz), norm3(h0x, h0y, h0z));  // never lengthened
    } else {
      EXPECT_EQ(fx, sx);  // the trial force and the spring as they were, bit for bit
      EXPECT_EQ(fy, sy);
      EXPECT_EQ(fz, sz);
      EXPECT_EQ(hx, h0x);
      EXPECT_EQ(hy, h0y);
      EXPECT_EQ(hz, h0z);
    }
  }
  EXPECT_GT(slid, 100);
  EXPECT_LT(slid, 900);
  EXPECT_EQ(coulomb_limit(0.5, -4.0), 2.0);
}

TEST(ContactLaw, BondBreaksOnTensionOrShearAboveTheLimit) {
  const Coefficients c{100.0, 0.0, 25.0, 0.0};
  double f = 0.0;
  EXPECT_EQ(check_bond(c, -0.009, 0.0, 0.0, 0.0, 1.0, f), BondCheck::intact);  // 0.9 N tension
  EXPECT_EQ(check_bond(c, -0.011, 0.0, 0.0, 0.0, 1.0, f), BondCheck::tension);
  EXPECT_DOUBLE_EQ(f, 1.1);
  EXPECT_EQ(check_bond(c, 0.001, 0.03, 0.04, 0.0, 1.0, f), BondCheck::shear);  // |k_s h| = 1.25
  EXPECT_DOUBLE_EQ(f, 1.25);
  EXPECT_EQ(check_bond(c, 0.001, 0.024, 0.032, 0.0, 1.0, f), BondCheck::intact);  // 1.0 N
}

// The wall is the law's partner at rest: its contact-point velocity v + a (w x n) is the pair's
// v_i - v_j + (a_i w_i + a_j w_j) x n with v_j = w_j = 0 (the same value; for a normal along an
// axis, as the box's faces have, the same bits), and from there on both use the same functions.
TEST(ContactLaw, WallIsAPartnerAtRest) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const double rest[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 200; ++k) {
    const double b[6] = {g(rng), g(rng), g(rng), g(rng), g(rng), g(rng)};
    const int axis = k % 3;
    const double s = k % 2 ? 1.0 : -1.0;
    PairContact c{axis == 0 ? s : 0.0, axis == 1 ? s : 0.0, axis == 2 ? s : 0.0, 1e-6, 0.0, 0.0};
    c.ai = 1e-4 - c.delta;  // the wall's arm: centre to the plane
    double px, py, pz, wx, wy, wz;
    pair_contact_velocity<true>(b, rest, 1, c, px, py, pz);
    wall_contact_velocity<true>(b[0], b[1], b[2], b[3], b[4], b[5], c.ai, c.nx, c.ny, c.nz, wx,
                                wy, wz);
    EXPECT_DOUBLE_EQ(px, wx);
    EXPECT_DOUBLE_EQ(py, wy);
    EXPECT_DOUBLE_EQ(pz, wz);
  }
  // Its coefficients are the pair law's with m_eff = m (a partner of infinite mass).
  const double m = 1e-8;
  EXPECT_NEAR(effective_mass(m, 1e30), m, 1e-15 * m);
  const ContactStiffness w = wall_stiffness(1e-4, m, 1e6);
  EXPECT_DOUBLE_EQ(w.sq, std::sqrt(effective_mass(m, 1e300) * w.kn));
}

}  // namespace
}  // namespace entrain::dem::contact
