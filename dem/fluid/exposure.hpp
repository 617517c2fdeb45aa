// Exposure of a grain cut by the bed height (seed Eq. 6, 9) and the point of action of the drag.
#pragma once

namespace entrain::dem::fluid {

/// Share of a disc of radius r lying above a horizontal line at distance s = cut - centre
/// (the circular-segment fraction): (acos(s/r) - (s/r) sqrt(1 - (s/r)^2)) / pi, clamped to
/// [0, 1]. This is e = A_e / A_t of Eq. 6 for the projected disc on the plane normal to x.
double segment_fraction(double cut_minus_centre_m, double radius_m);

struct Exposure {
  double fraction = 0.0;      ///< e of Eq. 6, in [0, 1]
  double z_action_m = 0.0;    ///< point of action: mid-height of the exposed part (Sec. 2.2)
  double z_low_m = 0.0;       ///< lower end of the exposed part: max(cut, z_c - r)
  double z_high_m = 0.0;      ///< upper end: z_c + r
};

/// Exposure of a grain of centre height z_centre_m and radius radius_m above cut_height_m.
/// A grain whose top is at or below the cut has fraction 0 (and feels no drag).
Exposure exposure(double z_centre_m, double radius_m, double cut_height_m);

}  // namespace entrain::dem::fluid
