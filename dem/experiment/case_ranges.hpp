// Allowed values of the experiment case's own fields: the case validator and the scene parser
// (case_json.cpp) both use these. Material, air and wind fields are in common/field_ranges.hpp,
// the bed's in dem/bed/bed_ranges.hpp.
#pragma once

#include "common/range.hpp"

namespace entrain::dem::experiment::ranges {

using common::Range;

/// Tabulated wind: the u* the table was given at.
inline constexpr Range kTableUStar_m_s = Range::open_closed(0.0, 100.0);
/// A u* to run (rate list, guess).
inline constexpr Range kUStar_m_s = Range::closed(0.0, 100.0);
/// Lift coefficient C_L (used when lift is on).
inline constexpr Range kLiftCoefficient = Range::closed(0.0, 10.0);
/// Slope of the shelter line (used when shading is on).
inline constexpr Range kShadingSlope = Range::open_closed(0.0, 100.0);
/// Threshold window and rate run duration.
inline constexpr Range kWindow_s = Range::open_closed(0.0, 100.0);
/// Rate run transient; the validator also requires it below the duration.
inline constexpr Range kTransient_s = Range::closed(0.0, 100.0);
/// Blocks of the steadiness test.
inline constexpr Range kRateBlocks = Range::closed(2.0, 100.0);
/// Erosion limit of a rate run in diameters: 0 (off) or at least kMinErosion_d.
inline constexpr Range kMaxErosion_d = Range::closed(0.0, 1000.0);
inline constexpr double kMinErosion_d = 0.25;
/// Target take-off count of a rate run: 0 (off) or at least kMinTakeoffsPerBlock per block of
/// the steadiness test, the chi-square's rule of at least 5 expected counts per cell.
inline constexpr Range kRateTargetTakeoffs = Range::closed(0.0, 1e9);
inline constexpr int kMinTakeoffsPerBlock = 5;
/// Depth of the frozen layer in diameters: 0 (off) or at least kMinFrozenDepth_d.
inline constexpr Range kFrozenDepth_d = Range::closed(0.0, 1000.0);
inline constexpr double kMinFrozenDepth_d = 1.5;
/// Step counts (refreeze, trajectory sampling).
inline constexpr Range kEverySteps = Range::closed(1.0, 1e9);
/// Trajectories written by a rate run.
inline constexpr Range kTrajectorySample = Range::closed(0.0, 100000.0);

/// Threshold search.
inline constexpr Range kGrowth = Range::open_closed(1.0, 10.0);
inline constexpr Range kRelativeTolerance = Range{0.0, 1.0, false, false};  // (0, 1)
inline constexpr Range kMaxProbes = Range::closed(2.0, 1000.0);

/// The wind's ramp from 0 to u* (CaseSpec::wind_ramp_s); 0 = a step.
inline constexpr Range kWindRamp_s = Range::closed(0.0, 10.0);
/// The porosity read into H_bed = H0 - p d, when given as a number.
inline constexpr Range kHBedPorosity = Range::closed_open(0.0, 1.0);
/// Threshold window in sqrt(d / g); 0 = threshold_window_s.
inline constexpr Range kWindow_t_ref = Range::closed(0.0, 1e5);

/// Wind run options.
inline constexpr Range kRestSpeed_v_ref = Range::open_closed(0.0, 1e-2);
inline constexpr Range kRestHold_t_ref = Range::closed(0.1, 100.0);

}  // namespace entrain::dem::experiment::ranges
