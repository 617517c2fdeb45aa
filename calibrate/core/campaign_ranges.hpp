// The allowed values of a campaign's fields that are the campaign's own rules, shared by the
// campaign parser and the accuracy study (whose configurations are campaigns), so that both
// accept the same cases and presets. Physical fields take their range from
// common/field_ranges.hpp; the rules here say what a calibration case can be set up for.
#pragma once

#include <cstdint>
#include <string>

#include "common/constants.hpp"
#include "common/field_error.hpp"
#include "common/field_ranges.hpp"
#include "common/range.hpp"

namespace entrain::cal {

namespace case_ranges {
// Diameters are given in micrometres (the unit of the seed's Table 2 and Fig. 2). The band is
// narrower than a grain's physical range (0, 0.1] m: each case's box, grain count and time
// windows are sized in diameters by the presets, which are tuned for saltating grains of tens
// of micrometres to millimetres.
inline constexpr common::Range kDiameter_um = common::Range::closed(10.0, 10000.0);
// Bond strength F_Phi in grain weights G: the campaign's grid may reach beyond the physical
// range of one bond (the threshold search brackets whatever it is given).
inline constexpr common::Range kCohesion_G = common::Range::closed(0.0, 1e4);
// u* of the rate runs relative to each bed's measured threshold: above it, or nothing moves.
inline constexpr common::Range kUStarFactor = common::Range::open_closed(1.0, 100.0);
inline constexpr common::Range kUStarAbsolute_m_s = common::Range::open_closed(0.0, 100.0);
}  // namespace case_ranges

// The knobs of an accuracy preset (AccuracyPreset, campaign.hpp).
namespace preset_ranges {
inline constexpr common::Range kDtFraction = common::Range::open_closed(0.0, 0.2);  // dt / t_c
inline constexpr common::Range kBox_d = common::Range::closed(3.0, 1000.0);
inline constexpr common::Range kGrainsPerD2 = common::Range::open_closed(0.0, 100.0);
// threshold_window_s and rate_duration_s
inline constexpr common::Range kWindow_s = common::Range::open_closed(0.0, 100.0);
// rate_transient_s; also below rate_duration_s
inline constexpr common::Range kTransient_s = common::Range::closed(0.0, 100.0);
// rate_max_erosion_d: 0 (never) or in [kMinErosion_d, 1000]
inline constexpr common::Range kMaxErosion_d = common::Range::closed(0.0, 1000.0);
inline constexpr double kMinErosion_d = 0.25;
// rate_target_takeoffs: 0 (never) or in [kMinRateTargetTakeoffs, kMaxRateTargetTakeoffs], the
// least being 5 take-offs per block of the rate runs' 5-block steadiness test
inline constexpr std::int64_t kMinRateTargetTakeoffs = 25, kMaxRateTargetTakeoffs = 1000000000;
inline constexpr common::Range kH0_d = common::Range::open_closed(1.0, 1000.0);  // also below box_z_d
inline constexpr common::Range kFrozenDepth_d = common::Range::closed(0.0, 100.0);
inline constexpr common::Range kInsertHeight_d = common::Range::closed(0.0, 1000.0);  // at most box_z_d
inline constexpr common::Range kThresholdRelTol = common::Range::open_closed(0.0, 1.0);
inline constexpr int kRepeatsMin = 1, kRepeatsMax = 1000;
// The readings' knobs, the ranges of the experiment's case fields (dem/experiment/case_ranges.hpp)
inline constexpr common::Range kWindRamp_s = common::Range::closed(0.0, 10.0);
inline constexpr common::Range kHBedPorosity = common::Range::closed_open(0.0, 1.0);  // or "measured"
inline constexpr common::Range kWindow_t_ref = common::Range::closed(0.0, 1e5);
}  // namespace preset_ranges

// A material's density: the physical range of a grain density, then the campaign's own rule
// that the grain is denser than the air (seed Table 1): the threshold law (Eq. 12) has
// (rho_p - rho_f) / rho_f under its root, so a grain no denser than the air has no threshold to
// calibrate. Throws common::FieldError at `field`.
inline void check_grain_density(const std::string& field, double density_kg_m3) {
  common::check_range(field, density_kg_m3, common::ranges::kDensity_kg_m3, "kg/m^3");
  if (!(density_kg_m3 > common::kAirDensity_kg_m3))
    throw common::FieldError(common::FieldProblem::out_of_range, field,
                             "must be denser than the air (" + common::format_number(common::kAirDensity_kg_m3) +
                                 " kg/m^3), got " + common::format_number(density_kg_m3));
}

}  // namespace entrain::cal
