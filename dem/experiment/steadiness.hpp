// Is a take-off count steady over a window? The window is cut into blocks; the block counts are
// tested against a constant rate (chi-square), and the two halves' counts compared.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/experiment/takeoff.hpp"

namespace entrain::dem::experiment {

/// Regularized upper incomplete gamma function Q(a, x) (the chi-square survival function is
/// Q(k / 2, chi2 / 2) for k degrees of freedom).
double regularized_gamma_q(double a, double x);

struct Steadiness {
  std::int64_t count = 0;                 ///< take-offs in [start, end]
  std::vector<std::int64_t> block_counts;
  double p_value = 0.0;                   ///< chi-square of the block counts; 0 without events
  /// p_value >= 0.01, the first-half and second-half counts within 3 combined standard
  /// deviations, and at least one take-off per block.
  bool steady = false;
};

/// The take-offs in [start_s, end_s] (end_s > start_s) in `blocks` blocks.
Steadiness steadiness_of(const std::vector<TakeoffEvent>& events, double start_s, double end_s,
                         int blocks);

}  // namespace entrain::dem::experiment
