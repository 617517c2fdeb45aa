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
  double rate_uncertainty_per_m2_s = 0.0;  ///< Poisson: sqrt(n) / (A T); see count_stopped_rate
  double window_start_s = 0.0, window_end_s = 0.0;
  std::int64_t count_in_window = 0;
  /// Steadiness: chi-square of the block counts against a constant rate (rate_blocks blocks);
  /// steady when its p-value >= 0.01 and the first-half and second-half rates agree within 3
  /// combined standard deviations.
  bool steady = false;
  double steadiness_p_value = 0.0;
  std::vector<std::int64_t> block_counts;  ///< a run stopped at its target: before its last step
  double t_crit_s = -1.0;                  ///< first take-off time at this u*
  /// All events, bed heights, counts, cost; run.ended_eroded: the bed came down by
  /// spec.rate_max_erosion_d before rate_duration_s, and the window ended with the run.
  WindRun run;
};

/// The rate of a window that ended at its target-th event (target >= 3), window_s after its
/// start, over area_m2: (target - 1) / (A T), unbiased for a Poisson process (E[target / T] is
/// target / (target - 1) times the rate), and its standard deviation rate / sqrt(target - 2).
struct CountStoppedRate {
  double rate_per_m2_s = 0.0, uncertainty_per_m2_s = 0.0;
};
CountStoppedRate count_stopped_rate(std::int64_t target, double window_s, double area_m2);

/// Rate at u*: a wind run of spec.rate_duration_s; the steady window starts
/// spec.rate_transient_s after the first take-off and ends at the end of the run. A run whose
/// bed comes down by spec.rate_max_erosion_d ends there; its window then starts no later than
/// the take-off that brought the bed down by half that depth, so that it holds at least the
/// second half of the eroded grains (docs/physics.md (part 2), "A bed that erodes").
/// With spec.rate_target_takeoffs = N > 0 the run ends in the step of the window's N-th
/// take-off (run.ended_at_target) and the rate is count_stopped_rate(N, ...); a run that ends
/// otherwise first (duration, erosion) is measured as without a target.
RateResult measure_rate(const CaseSpec& s, const PreparedBed& bed, double u_star_m_s,
                        const ProgressFn& progress = {});

}  // namespace entrain::dem::experiment
