#include "dem/fluid/exposure.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"

namespace entrain::dem::fluid {

double segment_fraction(double s, double r) {
  if (!(r > 0.0)) return 0.0;
  const double x = s / r;
  if (x >= 1.0) return 0.0;
  if (x <= -1.0) return 1.0;
  const double f = (std::acos(x) - x * std::sqrt(1.0 - x * x)) / common::kPi;
  return std::clamp(f, 0.0, 1.0);
}

Exposure exposure(double z_centre_m, double radius_m, double cut_height_m) {
  Exposure e;
  e.z_high_m = z_centre_m + radius_m;
  e.z_low_m = std::max(cut_height_m, z_centre_m - radius_m);
  if (e.z_high_m <= cut_height_m) {
    e.z_low_m = e.z_high_m;
    e.z_action_m = e.z_high_m;
    return e;
  }
  e.fraction = segment_fraction(cut_height_m - z_centre_m, radius_m);
  e.z_action_m = 0.5 * (e.z_low_m + e.z_high_m);
  return e;
}

}  // namespace entrain::dem::fluid
