// The generalised Eq. 12 (seed Eq. 12; docs/scheme-format.md, "threshold (version 2)"), the
// three cohesion forms in one: u*t = A_N sqrt(((rho_p - rho_f)/rho_f) g d ((d / 1 mm)^(2 p_d0) +
// c_phi F^n_phi)) (d / 1 mm)^p_d, F = F_phi / G the bond strength in grain weights. p_d = p_d0 = 0
// is eq12-cohesion-power, p_d0 = 0 eq12-diameter-power, both bit for bit (a power 0 is exactly
// 1). The runtime (src/physics.hpp) and the fit (calibrate/fit/form_select.cpp) evaluate it here.
#pragma once

#include <cmath>

#include "common/constants.hpp"

namespace entrain::common {

// ((rho_p - rho_f)/rho_f) g d, Eq. 12's cohesionless term (m^2/s^2).
inline double threshold_buoyant_m2_s2(double density_kg_m3, double rho_f_kg_m3, double g_m_s2, double d_m) {
  return (density_kg_m3 - rho_f_kg_m3) / rho_f_kg_m3 * g_m_s2 * d_m;
}

inline double threshold_eq12_powers_m_s(double A_N, double c_phi, double n_phi, double p_d, double p_d0,
                                        double diameter_m, double density_kg_m3, double F_over_G,
                                        double rho_f_kg_m3, double g_m_s2) {
  const double buoyant = threshold_buoyant_m2_s2(density_kg_m3, rho_f_kg_m3, g_m_s2, diameter_m);
  const double rel_d = diameter_m / kThresholdReferenceDiameter_m;
  return A_N * std::sqrt(buoyant * (std::pow(rel_d, 2.0 * p_d0) + c_phi * std::pow(F_over_G, n_phi))) *
         std::pow(rel_d, p_d);
}

}  // namespace entrain::common
