// The rate-defined threshold (docs/nearbed-flow.md, "Threshold definitions"): the u* at which a
// bed's entrainment rate per area, N_e of Eq. 13, reaches a stated small rate, read off the rate
// runs a campaign makes. The seed's threshold (Sec. 2.4: the smallest u* that lifts a first grain
// within the window) depends on the box area A and the window T; this one does not, where the
// rate is stationary.
#pragma once

#include "calibrate/fit/scheme_fit.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace entrain::cal::fit {

// How the u* was read: between two measured rates, or beyond them along the power law of the
// two nearest (an extrapolation the report flags), or not at all (fewer than two runs with
// take-offs).
enum class RateReading { interpolated, extrapolated_below, extrapolated_above, none };
std::string rate_reading_name(RateReading r);

struct RateThreshold {
  RateReading reading = RateReading::none;
  double u_star_m_s = NAN;
  std::size_t runs_used = 0;  // rate runs with at least one take-off
};

// The u* at which the rate reaches n_ref_per_m2_s (> 0): the runs with take-offs in ascending
// u*, the first one at or above n_ref and the one before it, ln N interpolated linearly in
// ln u* (a local power law, the form the rate laws share near a node). Runs without a take-off
// bound the rate only and are left out; two nearest runs whose rate does not rise with u*
// give no extrapolation (reading none). Throws std::invalid_argument for n_ref <= 0 or NaN.
RateThreshold rate_defined_threshold(const std::vector<RatePoint>& rates, double n_ref_per_m2_s);

// The rate that the seed's definition reads: a stationary Poisson rate N on area A lifts a first
// grain within T with probability 1 - exp(-N A T), one half at N = ln 2 / (A T). The median of
// the first-take-off threshold over beds is then the rate-defined threshold at this rate.
// Throws std::invalid_argument unless both are > 0.
double first_takeoff_equivalent_rate_per_m2_s(double area_m2, double window_s);

}  // namespace entrain::cal::fit
