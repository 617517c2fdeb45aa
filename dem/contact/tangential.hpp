// Tangential spring-dashpot with history and Coulomb cap (seed Eq. 5, Cundall-Strack):
// the stored spring displacement h is rotated into the current contact plane each step (its
// normal component removed and its length kept), incremented by v_t dt, and the trial force
// F_t = -k_s h - c_s v_t is capped at mu |F_n| along its own direction. When the cap is hit the
// spring is shrunk so that it alone carries at most the cap, |k_s h| <= mu |F_n|; it is never
// lengthened. (Setting h = -(F_t + c_s v_t) / k_s, as LAMMPS does, or h = -F_t / k_s can store
// energy in the spring that no work put there, released later: a gain in grazing impacts.)
// Lane functions (lane.hpp): the scalar passes and the vectorised pair pass share them.
#pragma once

#include "dem/contact/lane.hpp"

namespace entrain::dem::contact {

/// The part of the contact point's relative velocity in the contact plane, v_t = v_r - v_n n.
ENTRAIN_CONTACT_FN void tangential_velocity(double vrx, double vry, double vrz, double vn,
                                            double nx, double ny, double nz, double& vtx,
                                            double& vty, double& vtz) {
  vtx = vrx - vn * nx;
  vty = vry - vn * ny;
  vtz = vrz - vn * nz;
}

/// Rotate the history vector h into the plane normal to n (|n| = 1), keeping |h|: remove the
/// normal component hn and rescale by s = |h_old| / |h_new| = (1 - x)^(-1/2), x = hn^2 / |h|^2.
/// The contact plane turns little per step (x ~ 1e-10), so the series 1 + x/2 + 3x^2/8 is exact
/// to round-off there and keeps the square root off the critical path. h along n (x >= 1)
/// leaves nothing in the plane; hn = 0 leaves h as it is (hn != 0 implies |h| > 0).
ENTRAIN_CONTACT_FN void rotate_history(double& hx, double& hy, double& hz, double nx, double ny,
                                       double nz) {
  const double hn = hx * nx + hy * ny + hz * nz;
  const double old2 = hx * hx + hy * hy + hz * hz;
  const bool turn = hn != 0.0;
  const double x = hn * hn / (turn ? old2 : 1.0);
  const double s = x < 1e-4 ? 1.0 + x * (0.5 + 0.375 * x)
                            : (x < 1.0 ? 1.0 / __builtin_sqrt(x < 1.0 ? 1.0 - x : 1.0) : 0.0);
  hx = turn ? (hx - hn * nx) * s : hx;
  hy = turn ? (hy - hn * ny) * s : hy;
  hz = turn ? (hz - hn * nz) * s : hz;
}

/// The spring's stretch in one step: h += v_t dt.
ENTRAIN_CONTACT_FN void advance_history(double& hx, double& hy, double& hz, double vtx,
                                        double vty, double vtz, double dt_s) {
  hx += vtx * dt_s;
  hy += vty * dt_s;
  hz += vtz * dt_s;
}

/// The history's step for a contact point moving at v_r: v_t, h rotated into the plane (for a
/// contact whose normal turns; a wall's is fixed, its h stays in plane) and stretched.
template <bool TURNING_NORMAL>
ENTRAIN_CONTACT_FN void advance_spring(double& hx, double& hy, double& hz, double vrx, double vry,
                                       double vrz, double vn, double nx, double ny, double nz,
                                       double dt_s, double& vtx, double& vty, double& vtz) {
  tangential_velocity(vrx, vry, vrz, vn, nx, ny, nz, vtx, vty, vtz);
  if (TURNING_NORMAL) rotate_history(hx, hy, hz, nx, ny, nz);
  advance_history(hx, hy, hz, vtx, vty, vtz, dt_s);
}

/// The uncapped spring-dashpot force, F_t = -k_s h - c_s v_t (a bond's tangential force).
ENTRAIN_CONTACT_FN void spring_force(double k_s, double c_s, double hx, double hy, double hz,
                                     double vtx, double vty, double vtz, double& ftx, double& fty,
                                     double& ftz) {
  ftx = -k_s * hx - c_s * vtx;
  fty = -k_s * hy - c_s * vty;
  ftz = -k_s * hz - c_s * vtz;
}

/// The Coulomb limit mu |F_n|.
ENTRAIN_CONTACT_FN double coulomb_limit(double mu, double Fn) { return mu * __builtin_fabs(Fn); }

/// If |F_t| > cap: scale F_t to cap along its direction and shrink h so that |k_s h| <= cap
/// (never lengthened). Returns true if sliding. Scaling by 1.0 where nothing is scaled is exact.
ENTRAIN_CONTACT_FN bool coulomb_cap(double k_s, double cap, double& hx, double& hy, double& hz,
                                    double& ftx, double& fty, double& ftz) {
  const double f2 = ftx * ftx + fty * fty + ftz * ftz;
  const bool slide = !(f2 <= cap * cap);  // implies f2 > 0
  const double sf = slide ? cap / __builtin_sqrt(slide ? f2 : 1.0) : 1.0;
  ftx *= sf;
  fty *= sf;
  ftz *= sf;
  const double h2 = hx * hx + hy * hy + hz * hz;
  const bool shrink = slide && k_s * k_s * h2 > cap * cap;  // implies h2 > 0
  const double sh = shrink ? cap / (k_s * __builtin_sqrt(shrink ? h2 : 1.0)) : 1.0;
  hx *= sh;
  hy *= sh;
  hz *= sh;
  return slide;
}

/// Given the updated history h and the tangential relative velocity v_t, the tangential force
/// with the Coulomb cap (h shrunk when it is hit). Returns true if sliding.
ENTRAIN_CONTACT_FN bool tangential_force(double k_s, double c_s, double cap, double& hx,
                                         double& hy, double& hz, double vtx, double vty,
                                         double vtz, double& ftx, double& fty, double& ftz) {
  spring_force(k_s, c_s, hx, hy, hz, vtx, vty, vtz, ftx, fty, ftz);
  return coulomb_cap(k_s, cap, hx, hy, hz, ftx, fty, ftz);
}

}  // namespace entrain::dem::contact
