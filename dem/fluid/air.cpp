#include "dem/fluid/air.hpp"

#include <cmath>

namespace entrain::dem::fluid {

double relaxation_time_s(double particle_density_kg_m3, double diameter_m, const Air& air) {
  return particle_density_kg_m3 * diameter_m * diameter_m /
         (18.0 * air.density_kg_m3 * air.kinematic_viscosity_m2_s);
}

double particle_reynolds(double diameter_m, double relative_speed_m_s, const Air& air) {
  return diameter_m * std::fabs(relative_speed_m_s) / air.kinematic_viscosity_m2_s;
}

double clift_factor(double reynolds) {
  // Eq. 8 is discontinuous at Re_p = 1 (1 vs 1.15); kept as printed.
  if (reynolds < 1.0) return 1.0;
  return 1.0 + 0.15 * std::pow(reynolds, 0.687);
}

}  // namespace entrain::dem::fluid
