// Candidate forms of the threshold, rate, take-off speed and alpha laws (docs/scheme-format.md,
// version 2), each fitted to a campaign's bed records by maximum likelihood, and the choice
// among them by held-out error and AIC (docs/calibration.md, "Choosing the forms").
#pragma once

#include <vector>

#include "calibrate/fit/scheme_fit.hpp"

namespace entrain::cal::fit {

// The rule: a candidate replaces the seed's form only when the campaign has at least
// `min_physical_beds` beds, the candidate's parameters are determined by the data, its AIC is
// at least `min_aic_gain` below the seed form's, and its held-out error is below the seed
// form's in every held-out split the campaign allows.
struct SelectionRule {
  std::size_t min_physical_beds = 3;
  double min_aic_gain = 2.0;
  // A table (threshold-table, power-table) replaces the selected law only where that law lacks
  // fit at this significance (docs/calibration.md, "Choosing the forms").
  double table_lack_of_fit_p = 0.01;
};

// Fits every candidate of every law for one material's records and selects; the selected
// non-seed forms get 95% intervals by the bootstrap over physical beds of FitOptions.
FormSelection select_forms(const std::vector<const BedRecord*>& beds, const FitOptions& o,
                           const SelectionRule& rule = {});

// The generalised Eq. 12 (common/threshold_law.hpp) for a fit's bed record, F = cohesion_G.
double threshold_diameter_powers(double A_N, double c_phi, double n_phi, double p_d, double p_d0,
                                 double diameter_m, double density_kg_m3, double cohesion_G,
                                 double rho_f_kg_m3, double g_m_s2);
// Eq. 13 times (u*/u*t)^m, zero at and below the threshold.
double rate_ratio_power(double xi, double m, double u_star_m_s, double u_star_t_m_s,
                        double diameter_m);
// eq13-ratio-power times (u*t / sqrt(g d))^q: the threshold in units of the grain's fall speed
// scale carries the bed's hold (cohesion) into the rate.
double rate_threshold_power(double xi, double m, double q, double u_star_m_s, double u_star_t_m_s,
                            double diameter_m, double g_m_s2);

}  // namespace entrain::cal::fit
