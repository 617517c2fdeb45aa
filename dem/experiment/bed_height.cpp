#include "dem/experiment/bed_height.hpp"

#include <cmath>
#include <string>

#include "dem/core/error.hpp"

namespace entrain::dem::experiment {

BedHeight::BedHeight(double h_bed0_m, double porosity, double area_m2)
    : h_(h_bed0_m), porosity_(porosity), area_(area_m2) {
  if (!(porosity >= 0.0 && porosity < 1.0))
    throw ConfigError("bed porosity must be in [0, 1), got " + std::to_string(porosity));
  if (!(area_m2 > 0.0)) throw ConfigError("bed area must be > 0, got " + std::to_string(area_m2));
}

void BedHeight::remove_volume(double v_m3) { h_ -= v_m3 / ((1.0 - porosity_) * area_); }

double BedHeight::eq11_absolute_m(double v_m3) const { return v_m3 / ((1.0 - porosity_) * area_); }

double start_bed_height_m(double h_bed_measured_m, double porosity_measured,
                          double porosity_reading, double diameter_m) {
  if (porosity_reading < 0.0) return h_bed_measured_m;
  return h_bed_measured_m + (porosity_measured - porosity_reading) * diameter_m;
}

}  // namespace entrain::dem::experiment
