// Allowed values of the bed spec's own fields (the physical ones, such as the diameter, are in
// common/field_ranges.hpp). The bed validator and the experiment scene parser both use these.
#pragma once

#include "common/field_ranges.hpp"
#include "common/range.hpp"
#include "dem/core/config.hpp"

namespace entrain::dem::bed::ranges {

using common::Range;

/// Each side of the box, in grain diameters.
inline constexpr Range kBoxSide_d = Range::closed(3.0, 1000.0);
/// Grains inserted.
inline constexpr double kGrainCountMax = 1e7;
inline constexpr Range kGrainCount = Range::closed(1.0, kGrainCountMax);
/// H0 in diameters; the validator also requires h0_d < box_z_d.
inline constexpr Range kH0_d = Range::open_closed(1.0, 1000.0);
/// Trim + re-calm repetitions.
inline constexpr Range kTrims = Range::closed(0.0, 10.0);
/// v_max / sqrt(g d) below which a bed is calm.
inline constexpr Range kCalmThreshold = Range::open_closed(0.0, 1.0);
/// dt = fraction * contact time, up to the engine's stable bound.
inline constexpr Range kDtFraction = Range::open_closed(0.0, TimeStepRule::max_fraction);
/// Insertion height in diameters: 0 (the whole box) or at least kMinInsertHeight_d; the
/// validator also requires it at most box_z_d.
inline constexpr Range kInsertHeight_d = Range::closed(0.0, 1000.0);
inline constexpr double kMinInsertHeight_d = 2.0;
/// Longest calm phase.
inline constexpr Range kMaxCalmTime_s = Range::open_closed(0.0, 100.0);
/// Magnitude of gravity.
inline constexpr Range kGravity_m_s2 = common::ranges::kGravity_m_s2;
/// OpenMP threads (0 = the OpenMP default).
inline constexpr Range kThreads = Range::closed(0.0, 1024.0);

}  // namespace entrain::dem::bed::ranges
