// Bed height during a run (seed Eq. 11).
#pragma once

namespace entrain::dem::experiment {

/// Eq. 11 gives H_bed = sum V_p / ((1 - p) Lx Ly) over the grains left. Its absolute value
/// differs from the start value H0 - p d (Sec. 2.4 step 3) by the looser wall and surface
/// layers, so the tracker anchors at H0 - p d and lowers it by Eq. 11's rate:
/// H_bed = H_bed0 - V_removed / ((1 - p) Lx Ly).
class BedHeight {
 public:
  BedHeight(double h_bed0_m, double porosity, double area_m2);
  void remove_volume(double v_m3);
  double value_m() const { return h_; }
  /// Eq. 11 in absolute form for a bed of solid volume v_m3: v / ((1 - p) A).
  double eq11_absolute_m(double solid_volume_m3) const;

 private:
  double h_;
  double porosity_;
  double area_;
};

/// H_bed at the wind's start, H0 - p d (Sec. 2.4 step 3), from the bed's own value
/// h_bed_measured_m = H0 - p_measured d: unchanged when porosity_reading < 0 (the measured
/// reading), else moved by (p_measured - porosity_reading) d (e.g. the seed's p = 0.5).
double start_bed_height_m(double h_bed_measured_m, double porosity_measured,
                          double porosity_reading, double diameter_m);

}  // namespace entrain::dem::experiment
