// The entrainment rate at one u* (seed Sec. 2.4, Fig. 6): take-offs per bed area and time over
// the steady window of a wind run, with its Poisson uncertainty and a steadiness test.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/experiment/case_spec.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

struct RateResult {
  double u_star_m_s = 0.0;
  double rate_per_m2_s = 0.0;              ///< grains per m^2 per s over the steady window
  double rate_uncertainty_per_m2_s = 0.0;  ///< Poisson: sqrt(n) / (A T)
  double window_start_s = 0.0, window_end_s = 0.0;
  std::int64_t count_in_window = 0;
  /// Steadiness: chi-square of the block counts against a constant rate (rate_blocks blocks);
  /// steady when its p-value >= 0.01 and the first-half and second-half rates agree within 3
  /// combined standard deviations.
  bool steady = false;
  double steadiness_p_value = 0.0;
  std::vector<std::int64_t> block_counts;
  double t_crit_s = -1.0;                  ///< first take-off time at this u*
  /// All events, bed heights, counts, cost; run.ended_eroded: the bed came down by
  /// spec.rate_max_erosion_d before rate_duration_s, and the window ended with the run.
  WindRun run;
};

/// Rate at u*: a wind run of spec.rate_duration_s; the steady window starts
/// spec.rate_transient_s after the first take-off and ends at the end of the run. A run whose
/// bed comes down by spec.rate_max_erosion_d ends there; its window then starts no later than
/// the take-off that brought the bed down by half that depth, so that it holds at least the
/// second half of the eroded grains (docs/physics.md (part 2), "A bed that erodes").
RateResult measure_rate(const CaseSpec& s, const PreparedBed& bed, double u_star_m_s,
                        const ProgressFn& progress = {});

}  // namespace entrain::dem::experiment
