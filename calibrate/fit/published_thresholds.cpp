#include "calibrate/fit/published_thresholds.hpp"

#include <cmath>

namespace entrain::cal {

double bagnold_1941_threshold_m_s(double d, double rho_p, const ThresholdAir& air) {
  const double a = 0.1;
  return a * std::sqrt((rho_p - air.density_kg_m3) * air.gravity_m_s2 * d / air.density_kg_m3);
}

namespace {

// Iversen & White's A at a given friction Reynolds number Re*t; 0 below their range.
double iversen_white_coefficient(double re_t, double k) {
  if (re_t <= 0.03) return 0.0;
  if (re_t <= 10.0) return 0.129 * k / std::sqrt(1.928 * std::pow(re_t, 0.092) - 1.0);
  return 0.120 * k * (1.0 - 0.0858 * std::exp(-0.0617 * (re_t - 10.0)));
}

}  // namespace

double iversen_white_1982_threshold_m_s(double d, double rho_p, const ThresholdAir& air) {
  const double k = std::sqrt(1.0 + 6e-7 / (rho_p * air.gravity_m_s2 * std::pow(d, 2.5)));
  const double scale = std::sqrt(rho_p * air.gravity_m_s2 * d / air.density_kg_m3);
  // A varies slowly with Re*t: start at A = 0.1 and iterate u -> A(u d / nu) scale to a fixed
  // point (a contraction over the law's range: |dA/dRe| Re / A < 0.1).
  double u = 0.1 * scale;
  for (int it = 0; it < 200; ++it) {
    const double a = iversen_white_coefficient(u * d / air.kinematic_viscosity_m2_s, k);
    if (a <= 0.0) return 0.0;
    const double next = a * scale;
    if (std::abs(next - u) <= 1e-12 * next) return next;
    u = next;
  }
  return u;
}

double shao_lu_2000_threshold_m_s(double d, double rho_p, const ThresholdAir& air, double gamma) {
  const double a_n = 0.0123;
  return std::sqrt(a_n * (rho_p * air.gravity_m_s2 * d / air.density_kg_m3 + gamma / (air.density_kg_m3 * d)));
}

namespace {
double shao_lu_default_gamma(double d, double rho_p, const ThresholdAir& air) {
  return shao_lu_2000_threshold_m_s(d, rho_p, air);
}
}  // namespace

const std::vector<PublishedThreshold>& published_thresholds() {
  static const std::vector<PublishedThreshold> curves = {
      {"bagnold_1941_m_s", "Bagnold 1941 (A = 0.1)", &bagnold_1941_threshold_m_s},
      {"iversen_white_1982_m_s", "Iversen and White 1982", &iversen_white_1982_threshold_m_s},
      {"shao_lu_2000_m_s", "Shao and Lu 2000 (gamma = 3e-4 kg/s^2)", &shao_lu_default_gamma},
  };
  return curves;
}

}  // namespace entrain::cal
