// Tangential spring-dashpot with history and Coulomb cap (seed Eq. 5, Cundall-Strack):
// the stored spring displacement h is rotated into the current contact plane each step (its
// normal component removed and its length kept), incremented by v_t dt, and the trial force
// F_t = -k_s h - c_s v_t is capped at mu |F_n| along its own direction. When the cap is hit the
// spring is shrunk so that it alone carries at most the cap, |k_s h| <= mu |F_n|; it is never
// lengthened. (Setting h = -(F_t + c_s v_t) / k_s, as LAMMPS does, or h = -F_t / k_s can store
// energy in the spring that no work put there, released later: a gain in grazing impacts.)
#pragma once

#include <cmath>

namespace entrain::dem::contact {

/// Rotate the history vector h into the plane normal to n (|n| = 1), keeping |h|: remove the
/// normal component hn and rescale by s = |h_old| / |h_new| = (1 - x)^(-1/2), x = hn^2 / |h|^2.
/// The contact plane turns little per step (x ~ 1e-10), so the series 1 + x/2 + 3x^2/8 is exact
/// to round-off there and keeps the square root off the kernel's critical path.
inline void rotate_history(double& hx, double& hy, double& hz, double nx, double ny, double nz) {
  const double hn = hx * nx + hy * ny + hz * nz;
  if (hn == 0.0) return;
  const double old2 = hx * hx + hy * hy + hz * hz;
  const double x = hn * hn / old2;
  hx -= hn * nx;
  hy -= hn * ny;
  hz -= hn * nz;
  double s;
  if (x < 1e-4) {
    s = 1.0 + x * (0.5 + 0.375 * x);
  } else if (x < 1.0) {
    s = 1.0 / std::sqrt(1.0 - x);
  } else {
    s = 0.0;  // h was along n: nothing of it lies in the plane
  }
  hx *= s;
  hy *= s;
  hz *= s;
}

/// Given the updated history h and the tangential relative velocity v_t, compute the
/// tangential force; if |F_t| > cap, scale F_t to cap and rescale h. Returns true if sliding.
inline bool tangential_force(double k_s, double c_s, double cap, double& hx, double& hy,
                             double& hz, double vtx, double vty, double vtz, double& ftx,
                             double& fty, double& ftz) {
  ftx = -k_s * hx - c_s * vtx;
  fty = -k_s * hy - c_s * vty;
  ftz = -k_s * hz - c_s * vtz;
  const double f2 = ftx * ftx + fty * fty + ftz * ftz;
  if (f2 <= cap * cap) return false;
  const double s = f2 > 0.0 ? cap / std::sqrt(f2) : 0.0;
  ftx *= s;
  fty *= s;
  ftz *= s;
  const double h2 = hx * hx + hy * hy + hz * hz;
  if (k_s * k_s * h2 > cap * cap) {
    const double sh = cap / (k_s * std::sqrt(h2));
    hx *= sh;
    hy *= sh;
    hz *= sh;
  }
  return true;
}

}  // namespace entrain::dem::contact
