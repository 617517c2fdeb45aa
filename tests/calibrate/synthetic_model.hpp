// Test-only: bed records drawn from KNOWN distributions, so that the fitter's output can be
// compared with the truth. Nothing here is physics; it is a generator with the structure of
// the DEM output (beds with a threshold, rates at several u*, take-offs per rate).
#pragma once

#include "calibrate/fit/scheme_fit.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <string>
#include <vector>

namespace entrain::cal::testing {

struct SyntheticTruth {
  std::string material = "sand";
  double density_kg_m3 = 2650.0;
  double A_N = 0.111;
  double threshold_noise = 0.08;  // relative, per bed (N(1, s) factor)
  double xi = 1.0e-2;
  double rate_noise = 0.10;       // relative, per rate point
  double speed_a_m_s = 0.10;      // median speed = a + b u*
  double speed_b = 0.62;
  double speed_sigma_ln = 0.21;
  double alpha_median_rad = 15.0 * M_PI / 180.0;
  double alpha_sigma_ln = 0.74;
  double beta_std_rad = 5.9 * M_PI / 180.0;
  std::size_t takeoffs_per_rate = 20;
};

inline fit::BedRecord synthetic_bed(const SyntheticTruth& t, double diameter_m, double cohesion_G,
                                    int repeat, const std::vector<double>& u_star_m_s,
                                    bool u_star_relative, gsl_rng* rng) {
  fit::BedRecord b;
  b.material = t.material;
  b.density_kg_m3 = t.density_kg_m3;
  b.diameter_m = diameter_m;
  b.cohesion_G = cohesion_G;
  b.repeat = repeat;
  b.threshold_found = true;
  const double x = fit::shao_lu_regressor(diameter_m, t.density_kg_m3, cohesion_G, 1.225, 9.8);
  b.u_star_t_m_s = t.A_N * x * (1.0 + gsl_ran_gaussian(rng, t.threshold_noise));
  b.t_crit_s = 0.01 * (1.0 + 0.1 * gsl_rng_uniform(rng));
  for (double us : u_star_m_s) {
    fit::RatePoint r;
    r.u_star_m_s = u_star_relative ? us * b.u_star_t_m_s : us;
    const double ratio = b.u_star_t_m_s / r.u_star_m_s;
    const double mean = r.u_star_m_s > b.u_star_t_m_s
                            ? t.xi * r.u_star_m_s * (1.0 - ratio * ratio) / std::pow(diameter_m, 3)
                            : 0.0;
    r.rate_per_m2_s = std::max(0.0, mean * (1.0 + gsl_ran_gaussian(rng, t.rate_noise)));
    r.rate_sigma_per_m2_s = mean * t.rate_noise;
    const double med = t.speed_a_m_s + t.speed_b * r.u_star_m_s;
    for (std::size_t k = 0; k < t.takeoffs_per_rate; ++k) {
      fit::Takeoff o;
      o.speed_m_s = gsl_ran_lognormal(rng, std::log(med), t.speed_sigma_ln);
      o.alpha_rad = gsl_ran_lognormal(rng, std::log(t.alpha_median_rad), t.alpha_sigma_ln);
      o.beta_rad = gsl_ran_gaussian(rng, t.beta_std_rad);
      r.takeoffs.push_back(o);
    }
    r.events = r.takeoffs.size();
    b.rates.push_back(std::move(r));
  }
  return b;
}

}  // namespace entrain::cal::testing
