// From per-bed measurements to the entrainment scheme of Table 3, with 95% intervals by
// bootstrap over beds: whole beds (repeats) are resampled, never single grains, because grains
// of one bed share its arrangement and are not independent.
#pragma once

#include "calibrate/fit/domain.hpp"
#include "calibrate/fit/stats.hpp"
#include "common/constants.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace entrain::cal::fit {

struct Takeoff {
  double speed_m_s = 0.0;  // |v| at take-off
  double alpha_rad = 0.0;  // atan(w/u), Sec. 3.3
  double beta_rad = 0.0;   // atan(v/u)
};

// Entrainment measured on one bed at one u*.
struct RatePoint {
  double u_star_m_s = 0.0;
  double rate_per_m2_s = 0.0;       // N_e of Eq. 13
  double rate_sigma_per_m2_s = 0.0; // its standard error (counting statistics)
  std::size_t events = 0;
  bool steady = true;  // the window passed the steadiness tests (docs/physics.md, "Rate")
  std::vector<Takeoff> takeoffs;
};

// Everything one bed (one repeat of one case) contributes to the fits.
struct BedRecord {
  std::string material;
  double diameter_m = 0.0;
  double density_kg_m3 = 0.0;
  double cohesion_G = 0.0;  // F_Phi in units of the grain weight G = m g
  int repeat = 0;
  // Records with the same non-empty bed_key were measured on one physical bed (the cohesion
  // levels of one material, d and repeat share it); the bootstrap resamples whole beds.
  std::string bed_key;
  bool threshold_found = false;
  double u_star_t_m_s = 0.0;
  double t_crit_s = 0.0;
  std::vector<RatePoint> rates;  // in the campaign's u* order (index = u* level)
};

struct FitOptions {
  double rho_f_kg_m3 = common::kAirDensity_kg_m3;  // Table 1
  double g_m_s2 = common::kGravity_m_s2;           // Table 1
  int bootstrap_replicates = 1000;
  std::uint64_t bootstrap_seed = 20240613;
  double level = 0.95;
  // A (material, d, cohesion, u* level) group enters the speed regression with at least this
  // many take-offs; smaller groups give a sigma_ln too noisy to use.
  std::size_t min_group_takeoffs = 5;
  // Fit the candidate forms of format version 2 and select among them (MaterialFit::forms).
  // Off by default, so that a caller who does not ask (the study's many refits) pays nothing
  // and gets the seed-form fit alone; the calibration's fit_options_of turns it on.
  bool select_forms = false;
};

struct Estimate {
  double value = 0.0;
  Interval ci;                 // bootstrap percentile interval at FitOptions::level
  std::size_t samples = 0;     // data points behind the value (take-offs, rate points or beds)
  std::size_t beds = 0;        // beds behind the value
  double ks_p = -1.0;          // KS p-value where the estimate is a distribution fit, else -1
};

// One take-off speed group: one (d, cohesion, u* level) of one material, repeats pooled.
struct SpeedGroup {
  double diameter_m = 0.0;
  double cohesion_G = 0.0;
  std::size_t level = 0;
  double u_star_m_s = 0.0;  // mean u* of the group's rate points
  LognormalFit fit;
};

// Candidate forms of one law (docs/scheme-format.md, version 2) and the choice among them by
// held-out error and information criterion (docs/calibration.md, "Choosing the forms").
enum class Law { threshold, rate, takeoff_speed, takeoff_angle_alpha };

struct FormParameter {
  std::string name;   // as the scheme format names it ("A_N", "c_phi", "m", "shape_k", ...)
  Estimate estimate;  // value; 95% interval over beds where the form is selected
};

struct FormCandidate {
  std::string form;  // the format's name: "jia-wang-eq12", "eq12-cohesion-power", "weibull", ...
  std::vector<FormParameter> params;
  bool identifiable = false;  // the campaign determines its parameters
  // A table of the campaign's nodes (threshold-table, power-table), not a law: it replaces the
  // law the rule selects only where that law lacks fit (docs/calibration.md, "Choosing the forms").
  bool tabulated = false;
  int k = 0;                  // parameters of the likelihood (a fitted scatter included)
  std::size_t n = 0;          // data of the likelihood
  double log_likelihood = 0.0, aic = 0.0, bic = 0.0;
  // Over-dispersion phi the criteria were divided by (QAIC, QBIC: rates, whose counts scatter
  // from bed to bed beyond Poisson); 1 where the likelihood has its own scatter.
  double dispersion = 1.0;
  // Held-out error (LawSelection::heldout_measure), leaving out one physical bed, one cohesion
  // level, one diameter in turn; NaN where the campaign has too few beds or levels.
  double heldout_bed = 0.0, heldout_cohesion = 0.0, heldout_diameter = 0.0;
  double ks_p = -1.0;  // shapes: KS p-value against the fitted distribution

  // The parameter `name` (a table's "nodes/<i>/<value>"); nullptr where the form has none.
  const Estimate* parameter(const std::string& name) const {
    for (const FormParameter& p : params)
      if (p.name == name) return &p.estimate;
    return nullptr;
  }
  // How many nodes a table form has (its parameters "nodes/<i>/..."; 0 for a law).
  std::size_t table_nodes() const {
    std::size_t n = 0;
    while (parameter("nodes/" + std::to_string(n) + "/d_m")) ++n;
    return n;
  }
};

struct LawSelection {
  Law law = Law::threshold;
  std::string heldout_measure;           // what the held-out numbers are
  std::vector<FormCandidate> candidates; // [0]: the seed's form
  std::size_t selected = 0;
  std::string reason;                    // why this candidate (the rule, with its numbers)
};

struct FormSelection {
  std::vector<LawSelection> laws;  // threshold, rate, take-off speed, alpha
  const FormCandidate& selected(Law l) const;
  bool seed_forms_only() const;    // every law keeps the seed's form
};

struct MaterialFit {
  std::string material;
  double density_kg_m3 = 0.0;
  std::size_t beds = 0;           // records
  std::size_t physical_beds = 0;  // distinct bed_key: the bootstrap's resampling units
  std::size_t beds_without_threshold = 0;
  Estimate A_N;             // Eq. 12, square-root form
  Estimate xi;              // Eq. 13
  Estimate speed_median_a;  // median take-off speed = a + b u*  [m/s]
  Estimate speed_median_b;  //                                  [-]
  Estimate speed_mean_a;    // mean take-off speed = a + b u*
  Estimate speed_mean_b;
  Estimate speed_sigma_ln;  // constant log-width of the speed (pooled over groups)
  Estimate speed_cv;        // std/mean of the speed: sigma_u = cv * mean_u
  Estimate alpha_median_rad, alpha_sigma_ln;
  Estimate beta_mean_rad, beta_std_rad;
  std::size_t alpha_excluded = 0;  // take-offs with alpha <= 0 (lognormal needs > 0)
  std::vector<SpeedGroup> speed_groups;
  FormSelection forms;
  CalibratedDomain domain;  // where the fit holds: the campaign's diameters, cohesions and u*
};

struct SchemeFit {
  std::vector<MaterialFit> materials;  // sorted by name
  FitOptions options;
  int bootstrap_failed = 0;  // replicates whose refit was degenerate, left out of the intervals
};

// Eq. 12 regressor: sqrt(((rho_p - rho_f)/rho_f) g d + gamma/(rho_f d)), gamma = F_Phi / d,
// F_Phi = cohesion_G * m g. u*t = A_N * shao_lu_regressor(...).
double shao_lu_regressor(double diameter_m, double density_kg_m3, double cohesion_G,
                         double rho_f_kg_m3, double g_m_s2);

// Throws std::invalid_argument for empty input or records that cannot be fitted (names the
// record and field).
SchemeFit fit_scheme(const std::vector<BedRecord>& beds, const FitOptions& options);

}  // namespace entrain::cal::fit
