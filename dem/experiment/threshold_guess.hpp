// Starting points of the threshold search: Shao & Lu (2000), and guesses from the thresholds
// already measured on the same bed at other bond strengths (docs/calibration.md, "Threshold
// search").
#pragma once

#include <vector>

#include "dem/experiment/case_spec.hpp"

namespace entrain::dem::experiment {

/// A threshold already measured on the same bed at another bond strength.
struct KnownThreshold {
  double bond_strength_G = 0.0;
  double u_star_t_m_s = 0.0;
};

/// Starting guess for find_threshold on a bed whose thresholds at other bond strengths are
/// known (docs/calibration.md, "Threshold search"), from the form of Eq. 12, u*t^2 linear in
/// F_Phi: none known -> Shao & Lu; one -> that value plus Shao & Lu's change of u*t^2 between the
/// two bond strengths; two or more -> the straight line of u*t^2 through the two known
/// points nearest in F_Phi. Entries with a non-positive or non-finite u*t are ignored; the
/// result is at least the largest known u*t at a weaker bond (thresholds grow with cohesion).
/// points_used (if given) gets how many known thresholds the guess rests on: 0, 1 or 2.
double threshold_guess_m_s(const CaseSpec& s, const std::vector<KnownThreshold>& known,
                           int* points_used = nullptr);

/// Shao & Lu (2000) threshold, Eq. 12 square-root form, A_N = 0.111, gamma = F_Phi / d, under
/// the seed's gravity (common::kGravity_m_s2, the engine's default).
double shao_lu_threshold_m_s(const CaseSpec& s);

}  // namespace entrain::dem::experiment
