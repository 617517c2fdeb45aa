#include "dem/experiment/rest_detector.hpp"

#include <algorithm>
#include <cmath>

namespace entrain::dem::experiment {

RestDetector::RestDetector(double rest_speed_m_s, double hold_s, double steady_from_s,
                           const StepMotion& motion, WindRun& run)
    : still2_(std::pow(rest_speed_m_s, 2)), hold_s_(hold_s), steady_from_s_(steady_from_s), motion_(motion),
      run_(run) {}

void RestDetector::start_hold(double t, double v2) {
  since_ = t;
  half_max2_[0] = half_max2_[1] = v2;
}

bool RestDetector::after_step(Engine&, const WindStep& step) {
  const double t = step.time_s, v2max = motion_.max_speed2_m2_s2();
  if (t < steady_from_s_ || !(v2max < still2_)) {
    since_ = -1.0;
    return false;
  }
  if (since_ < 0.0) {
    start_hold(t, v2max);
    return false;
  }
  double& half = half_max2_[t - since_ < 0.5 * hold_s_ ? 0 : 1];
  half = std::max(half, v2max);
  if (t - since_ < hold_s_) return false;
  if (half_max2_[1] <= 1.0201 * half_max2_[0]) {  // within 1% in speed
    run_.ended_at_rest = true;
    run_.at_rest_from_s = since_;
    return true;
  }
  start_hold(t, v2max);  // something speeds up: hold again from here
  return false;
}

}  // namespace entrain::dem::experiment
