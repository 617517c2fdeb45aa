// Tangential spring-dashpot with history and Coulomb cap (seed Eq. 5, Cundall-Strack):
// the stored spring displacement h is rotated into the current contact plane each step (its
// normal component removed and its length kept), incremented by v_t dt, and the trial force
// F_t = -k_s h - c_s v_t is capped at mu |F_n|; when the cap is hit the spring is rescaled so
// that -k_s h - c_s v_t equals the capped force (the slip is dissipated, never stored).
#pragma once

#include <cmath>

namespace entrain::dem::contact {

/// Rotate the history vector h into the plane normal to n (|n| = 1), keeping |h|.
inline void rotate_history(double& hx, double& hy, double& hz, double nx, double ny, double nz) {
  const double hn = hx * nx + hy * ny + hz * nz;
  if (hn == 0.0) return;
  const double old2 = hx * hx + hy * hy + hz * hz;
  hx -= hn * nx;
  hy -= hn * ny;
  hz -= hn * nz;
  const double new2 = hx * hx + hy * hy + hz * hz;
  if (new2 > 0.0) {
    const double s = std::sqrt(old2 / new2);
    hx *= s;
    hy *= s;
    hz *= s;
  }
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
  const double inv_ks = 1.0 / k_s;
  hx = -(ftx + c_s * vtx) * inv_ks;
  hy = -(fty + c_s * vty) * inv_ks;
  hz = -(ftz + c_s * vtz) * inv_ks;
  return true;
}

}  // namespace entrain::dem::contact
