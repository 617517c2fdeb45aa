#include "dem/experiment/takeoff.hpp"

#include <cmath>

#include "common/constants.hpp"

namespace entrain::dem::experiment {

double takeoff_alpha_deg(Vec3 v) { return std::atan2(v.z, v.x) * 180.0 / common::kPi; }

double takeoff_beta_deg(Vec3 v) {
  if (v.x == 0.0) return v.y > 0.0 ? 90.0 : (v.y < 0.0 ? -90.0 : 0.0);
  return std::atan(v.y / v.x) * 180.0 / common::kPi;
}

}  // namespace entrain::dem::experiment
