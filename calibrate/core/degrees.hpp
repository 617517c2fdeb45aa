// Degrees per radian, for the angles that the result files and the scheme carry in degrees.
// Multiplying by it (rather than dividing by common::kRadPerDegree) is the rounding those files
// are written with.
#pragma once

#include "common/constants.hpp"

namespace entrain::cal {

inline constexpr double kDegPerRad = 180.0 / common::kPi;

}  // namespace entrain::cal
