// Linear spring-dashpot normal contact (seed Eq. 4), with the readings of docs/physics.md:
//  - k_n = pi d E / 4 per grain; for two grains the harmonic mean of the two stiffnesses,
//    k_n = 2 k_a k_b / (k_a + k_b) = pi E r_a r_b / (r_a + r_b) (equals pi d E / 4 for equal
//    grains); a wall contact uses the grain's own k_n.
//  - the dashpot is c_n = 2 beta_n sqrt(m_eff k_n) with beta_n a damping ratio and
//    m_eff = m_a m_b / (m_a + m_b) (m_eff = m for a wall), so the head-on restitution is
//    e = exp(-pi beta / sqrt(1 - beta^2)) and the contact lasts pi / (omega_0 sqrt(1 - beta^2)).
#pragma once

#include <cmath>

#include "common/constants.hpp"
#include "dem/contact/lane.hpp"

namespace entrain::dem::contact {

using common::kPi;

/// k_n of one grain against a wall, pi d E / 4.
ENTRAIN_CONTACT_FN double wall_normal_stiffness(double radius_m, double E_Pa) {
  return kPi * (2.0 * radius_m) * E_Pa / 4.0;
}

/// k_n of a grain pair: harmonic mean of pi d_a E / 4 and pi d_b E / 4.
ENTRAIN_CONTACT_FN double pair_normal_stiffness(double ra_m, double rb_m, double E_Pa) {
  return kPi * E_Pa * ra_m * rb_m / (ra_m + rb_m);
}

/// Reduced mass of a pair.
ENTRAIN_CONTACT_FN double effective_mass(double ma_kg, double mb_kg) {
  return ma_kg * mb_kg / (ma_kg + mb_kg);
}

/// Analytic restitution coefficient of the damped linear oscillator with damping ratio beta.
inline double restitution(double beta) {
  return std::exp(-kPi * beta / std::sqrt(1.0 - beta * beta));
}

/// Analytic duration of a head-on contact (the overlap returns to zero).
inline double contact_duration_s(double m_eff_kg, double k_N_m, double beta) {
  return kPi / (std::sqrt(k_N_m / m_eff_kg) * std::sqrt(1.0 - beta * beta));
}

/// Rate of the overlap, d(delta)/dt = v_r . n, of the contact point's relative velocity v_r
/// (v_i - v_j at the contact point, n from i to j).
ENTRAIN_CONTACT_FN double normal_velocity(double vrx, double vry, double vrz, double nx,
                                          double ny, double nz) {
  return vrx * nx + vry * ny + vrz * nz;
}

/// Signed normal force magnitude (> 0 repulsive): F_n = k_n delta + c_n d(delta)/dt.
ENTRAIN_CONTACT_FN double normal_force(double k_n, double c_n, double overlap_m,
                                       double overlap_rate_m_s) {
  return k_n * overlap_m + c_n * overlap_rate_m_s;
}

/// Elastic energy of a contact's springs: k_n delta^2 / 2 + k_s |h|^2 / 2 (k_s = k_n / kappa*).
inline double spring_energy_J(double k_n, double inv_kstar, double overlap_m, double hx,
                              double hy, double hz) {
  return 0.5 * k_n * overlap_m * overlap_m + 0.5 * k_n * inv_kstar * (hx * hx + hy * hy + hz * hz);
}

}  // namespace entrain::dem::contact
