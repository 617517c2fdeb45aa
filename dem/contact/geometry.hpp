// Geometry and kinematics of a contact: the minimum image on periodic axes, the normal, overlap
// and lever arms of a grain pair, the force on a grain and the direction of its torque, and the
// contact point's relative velocity for either partner (another grain, or a wall at rest).
// Lane functions (lane.hpp). Conventions: n points from grain i to its partner; the force on i
// is -F_n n + F_t, on the partner the opposite.
#pragma once

#include <cstddef>

#include "dem/contact/lane.hpp"

namespace entrain::dem::contact {

/// Minimum image of a separation d along an axis of period L, for |d| < 3 L / 2 (grains inside
/// the box or one period out); half_L = L / 2, +inf on an axis that is not periodic.
ENTRAIN_CONTACT_FN double minimum_image(double d, double L, double half_L) {
  return d > half_L ? d - L : (d < -half_L ? d + L : d);
}

/// The nearest image of a separation d along an axis of period L, for any d (the queries between
/// steps, where positions need not lie in the box).
ENTRAIN_CONTACT_FN double nearest_image(double d, double L) {
  return d - L * __builtin_nearbyint(d / L);
}

/// Whether two grains at squared distance r2 overlap.
ENTRAIN_CONTACT_FN bool touching(double r2, double Ri, double Rj) {
  const double rs = Ri + Rj;
  return r2 < rs * rs;
}

/// A grain pair's contact, from the separation d = x_j - x_i (minimum image) and r2 = |d|^2.
struct PairContact {
  double nx, ny, nz;  ///< unit normal from i to j (+z for coincident centres)
  double delta;       ///< overlap R_i + R_j - |d|, m
  double ai, aj;      ///< arms from the centres to the contact point, m
};

ENTRAIN_CONTACT_FN PairContact pair_contact(double dx, double dy, double dz, double r2, double Ri,
                                            double Rj) {
  PairContact c;
  const double r = __builtin_sqrt(r2);
  const bool pos = r > 0.0;
  const double inv_r = 1.0 / (pos ? r : 1.0);
  c.nx = pos ? dx * inv_r : 0.0;
  c.ny = pos ? dy * inv_r : 0.0;
  c.nz = pos ? dz * inv_r : 1.0;
  c.delta = (Ri + Rj) - r;
  c.ai = Ri - 0.5 * c.delta;
  c.aj = Rj - 0.5 * c.delta;
  return c;
}

/// Relative velocity of the contact point of a grain pair, v_i - v_j + (a_i w_i + a_j w_j) x n
/// (the spin term with ROT). bi, bj: v x y z then w x y z of each grain, s apart.
template <bool ROT>
ENTRAIN_CONTACT_FN void pair_contact_velocity(const double* bi, const double* bj, std::ptrdiff_t s,
                                              const PairContact& c, double& vrx, double& vry,
                                              double& vrz) {
  vrx = bi[0] - bj[0];
  vry = bi[s] - bj[s];
  vrz = bi[2 * s] - bj[2 * s];
  if (ROT) {
    const double sx = c.ai * bi[3 * s] + c.aj * bj[3 * s];
    const double sy = c.ai * bi[4 * s] + c.aj * bj[4 * s];
    const double sz = c.ai * bi[5 * s] + c.aj * bj[5 * s];
    vrx += sy * c.nz - sz * c.ny;
    vry += sz * c.nx - sx * c.nz;
    vrz += sx * c.ny - sy * c.nx;
  }
}

/// The same against a wall at rest (normal n, arm a): v + a (w x n), the wall a partner of zero
/// velocity. Written a (w x n) rather than the pair's (a w) x n: the two round differently.
template <bool ROT>
ENTRAIN_CONTACT_FN void wall_contact_velocity(double vx, double vy, double vz, double wx,
                                              double wy, double wz, double a, double nx, double ny,
                                              double nz, double& vrx, double& vry, double& vrz) {
  vrx = vx;
  vry = vy;
  vrz = vz;
  if (ROT) {
    vrx += a * (wy * nz - wz * ny);
    vry += a * (wz * nx - wx * nz);
    vrz += a * (wx * ny - wy * nx);
  }
}

/// Force on grain i, -F_n n + F_t.
ENTRAIN_CONTACT_FN void force_on_i(double Fn, double nx, double ny, double nz, double ftx,
                                   double fty, double ftz, double& Fx, double& Fy, double& Fz) {
  Fx = -Fn * nx + ftx;
  Fy = -Fn * ny + fty;
  Fz = -Fn * nz + ftz;
}

/// n x F_t: the torque on i is a_i (n x F_t), on j a_j (n x F_t) (M = r x F with r = a_i n for
/// i and -a_j n for j, whose force is -F_t).
ENTRAIN_CONTACT_FN void torque_direction(double nx, double ny, double nz, double ftx, double fty,
                                         double ftz, double& cx, double& cy, double& cz) {
  cx = ny * ftz - nz * fty;
  cy = nz * ftx - nx * ftz;
  cz = nx * fty - ny * ftx;
}

}  // namespace entrain::dem::contact
