// Constants shared by the runtime, the DEM and the calibration: mathematical constants and the
// seed's Table 1 defaults. Each value is defined here once; a part that needs it includes this.
#pragma once

namespace entrain::common {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDegree = kPi / 180.0;
// The reference diameter of the threshold form eq12-diameter-power, (d / 1 mm)^p_d
// (docs/scheme-format.md): the fit and the runtime read it from here.
constexpr double kThresholdReferenceDiameter_m = 1e-3;

/// Seed Table 1: gravity, air, log law.
constexpr double kGravity_m_s2 = 9.8;
constexpr double kAirDensity_kg_m3 = 1.225;
constexpr double kAirKinematicViscosity_m2_s = 1.5e-5;
constexpr double kKarman = 0.4;

/// Mass of a solid sphere of diameter d, m = rho pi d^3 / 6 (the grain weight G = m g is the
/// unit of the bond strength F_phi, seed Table 2). Evaluated left to right in this order
/// everywhere, so every part gets the same bits for the same grain.
inline double sphere_mass_kg(double density_kg_m3, double diameter_m) {
  return density_kg_m3 * kPi * diameter_m * diameter_m * diameter_m / 6.0;
}

}  // namespace entrain::common
