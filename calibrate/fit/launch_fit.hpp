// Fits of one launch record of a set of take-offs (docs/calibration.md, "Launch at last
// contact"): the same distributions the scheme fits to the criterion's record (seed Table 3:
// lognormal speed, lognormal alpha, normal beta), so the record at the criterion and the one at
// last contact can be set side by side on the same take-offs.
#pragma once

#include <cstddef>
#include <vector>

#include "calibrate/fit/stats.hpp"

namespace entrain::cal::fit {

struct LaunchSample {
  double speed_m_s = 0.0;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
};

struct LaunchFits {
  std::size_t n = 0;                    // take-offs given
  bool speed_ok = false, alpha_ok = false, beta_ok = false;  // each needs >= 2 values
  LognormalFit speed;                   // of |V| in m/s, over |V| > 0
  LognormalFit alpha;                   // of alpha in degrees, over alpha > 0 (as the scheme)
  NormalFit beta;                       // of beta in degrees
  std::size_t alpha_left_out = 0;       // alpha <= 0: launched level, downward or backward
};

// The three fits of a sample; a fit with fewer than 2 usable values is left out (its _ok false).
LaunchFits fit_launch_record(const std::vector<LaunchSample>& samples);

}  // namespace entrain::cal::fit
