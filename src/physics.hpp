// Deterministic laws of the scheme (seed Eq. 12, 13) on the internal parameters. Not installed.
#pragma once

#include <cmath>
#include <limits>

#include "common/constants.hpp"
#include "common/rate_table.hpp"
#include "common/threshold_law.hpp"
#include "common/threshold_table.hpp"
#include "entrain/entrain.h"

namespace entrain::detail {

using common::kPi;

// Grain weight G = m g with m = rho_p pi d^3 / 6 (the unit of F_phi, seed Table 2). This is the
// runtime's own evaluation order, rho_p (pi / 6) d d d g, not common::sphere_mass_kg's
// (rho pi d d d / 6): the two round differently for about half of all inputs, and thresholds
// and counts with a weight-based cohesion carry these bits (tests/runtime/test_physics.cpp
// pins them).
inline double grain_weight_N(double rho_p, double d, double g) {
  return rho_p * (kPi / 6.0) * d * d * d * g;
}

// gamma of Eq. 12 for the requested cohesion; NaN when the kind is unknown or the value invalid.
inline double cohesion_gamma_N_m(const entrain_material_params& p, double d, double g, int kind,
                                 double value) {
  switch (kind) {
    case ENTRAIN_COHESION_SCHEME_DEFAULT:
      return p.cohesion_rule == 0
                 ? p.default_F_phi_over_weight * grain_weight_N(p.particle_density_kg_m3, d, g) / d
                 : p.gamma_N_m;
    case ENTRAIN_COHESION_F_PHI_OVER_WEIGHT:
      return value * grain_weight_N(p.particle_density_kg_m3, d, g) / d;
    case ENTRAIN_COHESION_F_PHI_N:
      return value / d;
    case ENTRAIN_COHESION_GAMMA_N_M:
      return value;
    default:
      return NAN;
  }
}

// The requested cohesion as F_phi / G, the calibrated domain's unit (G the grain weight at d);
// NaN when the kind is unknown. Where the kind states F_phi / G it is taken as given, so that a
// value on the domain's edge is on it bit for bit.
inline double cohesion_F_over_G(const entrain_material_params& p, double d, double g, int kind, double value) {
  switch (kind) {
    case ENTRAIN_COHESION_SCHEME_DEFAULT:
      return p.cohesion_rule == 0 ? p.default_F_phi_over_weight
                                  : p.gamma_N_m * d / grain_weight_N(p.particle_density_kg_m3, d, g);
    case ENTRAIN_COHESION_F_PHI_OVER_WEIGHT:
      return value;
    case ENTRAIN_COHESION_F_PHI_N:
      return value / grain_weight_N(p.particle_density_kg_m3, d, g);
    case ENTRAIN_COHESION_GAMMA_N_M:
      return value * d / grain_weight_N(p.particle_density_kg_m3, d, g);
    default:
      return NAN;
  }
}

// Threshold form 4, threshold-table (common/threshold_table.hpp): the threshold at each node of a
// campaign.
using common::ThresholdTable;

// Eq. 12, square-root form (form 0; the loader converts the squared form), or a version 2 form:
// 1 eq12-cohesion-power, 2 eq12-diameter-power, 3 eq12-diameter-powers, the generalised Eq. 12 of
// common/threshold_law.hpp with F = F_phi / G, F_phi = gamma d and G the grain weight. c_phi =
// (pi/6) rho_p / (rho_p - rho_f), n_phi = 1 in form 1 is Eq. 12 itself; forms 2 and 3 follow the
// DEM's thresholds, which grow faster with d than Eq. 12's sqrt(d) (docs/physics.md, "Thresholds
// against data"). Form 4 is the threshold table above (`table`, the material's; NaN without one).
inline double threshold_u_star(const entrain_material_params& p, const ThresholdTable* table,
                               const entrain_constants& c, double d, double gamma) {
  const double rho_f = c.air_density_kg_m3;
  if (p.threshold_form != 0) {
    const double f_over_G = gamma * d / grain_weight_N(p.particle_density_kg_m3, d, c.gravity_m_s2);
    if (p.threshold_form == 4)
      return table ? common::threshold_table_m_s(*table, d, f_over_G, p.particle_density_kg_m3, rho_f, c.gravity_m_s2)
                   : std::numeric_limits<double>::quiet_NaN();
    const double p_d = p.threshold_form == 1 ? 0.0 : p.threshold_p_d;
    const double p_d0 = p.threshold_form == 3 ? p.threshold_p_d0 : 0.0;
    return common::threshold_eq12_powers_m_s(p.A_N_sqrt, p.threshold_c_phi, p.threshold_n_phi, p_d, p_d0, d,
                                             p.particle_density_kg_m3, f_over_G, rho_f, c.gravity_m_s2);
  }
  const double buoyant = common::threshold_buoyant_m2_s2(p.particle_density_kg_m3, rho_f, c.gravity_m_s2, d);
  return p.A_N_sqrt * std::sqrt(buoyant + gamma / (rho_f * d));
}

// Eq. 13, zero at and below the threshold. Written as xi (u*^2 - u*t^2) / u* / d^3, which is the
// same law; it goes to zero continuously at u* = u*t.
inline double rate_per_m2_s(double xi, double u_star, double u_star_t, double d) {
  if (!(u_star > u_star_t)) return 0.0;
  return xi * ((u_star - u_star_t) * (u_star + u_star_t) / u_star) / (d * d * d);
}

// Rate form 3, power-table (common/rate_table.hpp): the rate at each node of a campaign.
using common::RateTable;
using common::rate_power_table;

// The material's rate form: Eq. 13 (form 0, the function above, bit for bit) or the version 2
// form eq13-ratio-power, Eq. 13 times (u*/u*t)^m: zero at and below the threshold, continuous
// there, and not finite (NaN) for u*t = 0, where the ratio has no meaning.
// Form 2, eq13-threshold-power, multiplies form 1 by (u*t / sqrt(g d))^q: the threshold in
// units of the grain's fall speed scale carries how much harder the bed holds its grains
// (cohesion), which sets how many go once it fails. Form 3 is the power table above (`table`,
// the material's; NaN without one).
inline double rate_per_m2_s(const entrain_material_params& p, const RateTable* table, double u_star,
                            double u_star_t, double d) {
  if (p.rate_form == 3)
    return table ? rate_power_table(*table, p.constants.gravity_m_s2, u_star, u_star_t, d)
                 : std::numeric_limits<double>::quiet_NaN();
  if (p.rate_form == 0) return rate_per_m2_s(p.xi, u_star, u_star_t, d);
  if (!(u_star_t > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double ratio_form = rate_per_m2_s(p.xi, u_star, u_star_t, d) * std::pow(u_star / u_star_t, p.rate_m);
  if (p.rate_form == 1) return ratio_form;
  return ratio_form * std::pow(u_star_t / std::sqrt(p.constants.gravity_m_s2 * d), p.rate_q);
}

}  // namespace entrain::detail
