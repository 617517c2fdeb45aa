// The allowed values of a scheme's fields (docs/scheme-format.md, the tables of each section):
// one place for the loader and for the C API, which checks the constants a host passes with
// the same rules. Not installed.
#pragma once

#include <cstddef>

#include "common/field_ranges.hpp"
#include "common/range.hpp"
#include "entrain/entrain.h"

namespace entrain::detail::scheme_ranges {

using common::Range;

// constants. The particle density must also exceed the air density (checked where both are
// known).
inline constexpr Range kParticleDensity_kg_m3 = common::ranges::kDensity_kg_m3;
inline constexpr Range kAirDensity_kg_m3 = common::ranges::kAirDensity_kg_m3;
inline constexpr Range kGravity_m_s2 = common::ranges::kGravity_m_s2;
inline constexpr Range kAirKinematicViscosity_m2_s = common::ranges::kKinematicViscosity_m2_s;

// threshold (Eq. 12), cohesion, rate (Eq. 13).
inline constexpr Range kA_N = Range::open_closed(0.0, 10.0);
inline constexpr Range kDefaultFphiOverWeight = common::ranges::kBondStrength_G;
inline constexpr Range kGamma_N_m = Range::closed(0.0, 1.0);
inline constexpr Range kXi = Range::open_closed(0.0, 10.0);

// take-off speed (Eq. 14): the location a + b u* and the spread rules.
inline constexpr Range kSpeedLine = Range::closed(-1e3, 1e3);
inline constexpr Range kSigmaLn = Range::open_closed(0.0, 5.0);
inline constexpr Range kStdOverMean = Range::open_closed(0.0, 100.0);
inline constexpr Range kSpeedStd_m_s = Range::open_closed(0.0, 1e3);

// take-off angle alpha (Eq. 14) and lateral angle beta (Eq. 15), in degrees.
inline constexpr Range kAlpha_deg = Range{0.0, 90.0, false, false};
inline constexpr Range kBetaMean_deg = Range{-90.0, 90.0, false, false};
inline constexpr Range kAngleStd_deg = Range::open_closed(0.0, 1e3);

// Format version 2 forms: the generalised Eq. 12's cohesion efficiency and exponent, the
// exponent of Eq. 13's (u*/u*t) factor, the Weibull shapes and scale, and the launch reference
// height above the bed surface in grain diameters.
inline constexpr Range kCohesionEfficiency = Range::closed(0.0, 1e3);
inline constexpr Range kCohesionExponent = Range::closed(0.1, 4.0);
inline constexpr Range kThresholdDiameterExponent = Range::closed(-2.0, 3.0);
inline constexpr Range kRateRatioExponent = Range::closed(-5.0, 10.0);
inline constexpr Range kRateThresholdExponent = Range::closed(-5.0, 10.0);
// The power table's nodes (rate form power-table): the node's dimensionless threshold
// u*t / sqrt(g d), its rate at the threshold and its power of u*/u*t (the ratio power's range),
// and how many nodes a material may have.
inline constexpr Range kRateTableThreshold = Range::open_closed(0.0, 1e6);
inline constexpr Range kRateAtThreshold_per_m2_s = Range::open_closed(0.0, 1e20);
inline constexpr Range kRateTableExponent = kRateRatioExponent;
inline constexpr std::size_t kMaxRateTableNodes = 4096;
// The threshold table's nodes (threshold form threshold-table): the node's bond strength in grain
// weights (the campaign's), its threshold u*t and how many nodes a material may have.
inline constexpr Range kThresholdTableCohesion = common::ranges::kBondStrength_G;
inline constexpr Range kThresholdTableUStar_m_s = Range::open_closed(0.0, 1e3);
inline constexpr std::size_t kMaxThresholdTableNodes = kMaxRateTableNodes;
inline constexpr Range kWeibullShape = Range::closed(0.2, 50.0);
inline constexpr Range kLaunchReferenceHeight_d = Range::closed(0.0, 100.0);

// The calibrated domain (version 2, optional): diameters and cohesions as the fields they bound,
// the rate runs' u* over their bed's threshold (above it: the runs a rate law is fitted to) and
// their u*, and at most ENTRAIN_DOMAIN_MAX_LEVELS measured levels an axis.
inline constexpr Range kDomainDiameter_m = common::ranges::kDiameter_m;
inline constexpr Range kDomainCohesion = common::ranges::kBondStrength_G;
inline constexpr Range kDomainUStarOverThreshold = Range::open_closed(1.0, 1e3);
inline constexpr Range kDomainUStar_m_s = Range::open_closed(0.0, 1e3);
inline constexpr std::size_t kMaxDomainLevels = ENTRAIN_DOMAIN_MAX_LEVELS;

}  // namespace entrain::detail::scheme_ranges
