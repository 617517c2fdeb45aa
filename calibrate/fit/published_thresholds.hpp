// Published fluid thresholds of cohesionless (or naturally cohesive) beds, set beside the DEM's
// measured thresholds in the report's Fig. 2 and in docs/physics.md. Each law is the authors'
// fit to wind-tunnel data; none is used to fit or tune the DEM.
#pragma once

#include <string>
#include <vector>

#include "common/constants.hpp"

namespace entrain::cal {

/// The fluid the grain sits in and the gravity that holds it.
struct ThresholdAir {
  double density_kg_m3 = common::kAirDensity_kg_m3;
  double kinematic_viscosity_m2_s = common::kAirKinematicViscosity_m2_s;
  double gravity_m_s2 = common::kGravity_m_s2;
};

/// Bagnold (1941), fluid threshold: u*t = A sqrt((rho_p - rho_a) g d / rho_a) with A = 0.1,
/// Bagnold's value for grains above ~80 um.
double bagnold_1941_threshold_m_s(double diameter_m, double density_kg_m3, const ThresholdAir& air);

/// Iversen & White (1982), their Eq. 4-5 as restated by Marticorena & Bergametti (1995, Eq. 3-4):
/// u*t = A sqrt(rho_p g d / rho_a) with, for 0.03 < Re*t <= 10,
///   A = 0.129 K / sqrt(1.928 Re*t^0.092 - 1),
/// and for Re*t > 10,
///   A = 0.120 K (1 - 0.0858 exp(-0.0617 (Re*t - 10))),
/// K = sqrt(1 + 6e-7 / (rho_p g d^2.5)) (SI: 6e-7 kg m^0.5 s^-2, the authors' 0.006 g cm^0.5
/// s^-2), Re*t = u*t d / nu. Solved for u*t by fixed-point iteration on Re*t. Returns 0 where
/// Re*t falls below 0.03, outside the fit.
double iversen_white_1982_threshold_m_s(double diameter_m, double density_kg_m3, const ThresholdAir& air);

/// Shao & Lu (2000), Eq. 24: u*t = sqrt(A_N (rho_p g d / rho_a + gamma / (rho_a d))) with
/// A_N = 0.0123 and gamma = 3e-4 kg s^-2, the authors' fit (gamma between 1.65e-4 and 5e-4) to
/// the wind-tunnel thresholds of natural sands (Bagnold; Chepil; Zingg; Iversen & White).
double shao_lu_2000_threshold_m_s(double diameter_m, double density_kg_m3, const ThresholdAir& air,
                                  double gamma_kg_s2 = 3e-4);

/// One published curve: its key (CSV column), label (figure legend) and law.
struct PublishedThreshold {
  std::string key;
  std::string label;
  double (*threshold_m_s)(double diameter_m, double density_kg_m3, const ThresholdAir& air);
};

/// The three curves in the order the report draws them.
const std::vector<PublishedThreshold>& published_thresholds();

}  // namespace entrain::cal
