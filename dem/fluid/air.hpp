// Air properties and the particle relaxation time of the seed's Eq. 7.
#pragma once

#include "common/constants.hpp"

namespace entrain::dem::fluid {

/// Air at the seed's Table 1 values. The seed lists nu "in m s^-2": it is a kinematic
/// viscosity, so it is stored in m^2/s.
struct Air {
  double density_kg_m3 = common::kAirDensity_kg_m3;
  double kinematic_viscosity_m2_s = common::kAirKinematicViscosity_m2_s;
};

/// T_p = rho_p d^2 / (18 rho_f nu) (Eq. 7). Computed, never the seed's "~1e-2 s":
/// sand of 200 um gives about 0.32 s.
double relaxation_time_s(double particle_density_kg_m3, double diameter_m, const Air& air);

/// Re_p = d |V_r| / nu (Eq. 8).
double particle_reynolds(double diameter_m, double relative_speed_m_s, const Air& air);

/// Clift's correction f(Re_p) of Eq. 8: 1 below Re_p = 1, 1 + 0.15 Re_p^0.687 above.
double clift_factor(double reynolds);

}  // namespace entrain::dem::fluid
