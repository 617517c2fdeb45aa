// The accuracy-cost study (docs/accuracy.md): each accuracy preset and one-factor
// variations around the standard one run on one fixed small case; every configuration's
// scheme quantities are compared with the reference configuration's, beside its CPU time.
//
// This header holds the pure part: the study definition, the quantities taken from a fit, the
// errors against the reference, the bootstrap noise floor and the Pareto front. Running the
// DEM and storing results is in study_run.hpp; the command line in study_cli.hpp.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/core/campaign.hpp"
#include "calibrate/fit/scheme_fit.hpp"

namespace entrain::cal::study {

class StudyError : public std::invalid_argument {
 public:
  explicit StudyError(const std::string& what) : std::invalid_argument(what) {}
};

// The fixed small case every configuration runs: one material, one diameter, one cohesion,
// u* relative to each bed's measured threshold (as the calibration campaigns do).
struct StudyCase {
  MaterialSpec material{"sand", 2650.0};
  double diameter_m = 200e-6;
  double cohesion_G = 0.0;
  std::vector<double> u_star_factors{1.25, 1.6, 2.0};
  std::uint64_t seed = 2026;
  // mu_u is compared as the fitted median line a + b u* evaluated here (m/s).
  double u_star_eval_m_s = 0.45;
};

// One configuration: a complete accuracy preset and where it comes from.
struct StudyConfig {
  std::string name;         // [a-z0-9.-]: names its result directory
  std::string factor;       // "preset" for quick/standard/reference, else the varied knob
  std::string description;  // e.g. "dt_fraction 0.05 -> 0.1"
  AccuracyPreset preset;
};

struct StudyDefinition {
  StudyCase case_spec;
  std::vector<StudyConfig> configs;
  std::string reference = "reference";  // name of the configuration errors are measured against
  int bootstrap_replicates = 400;        // for the noise estimates (resampling whole beds)
  std::uint64_t bootstrap_seed = 11;
};

// The study's scale: the presets of calibrate/core/campaign.cpp with their footprint, window
// and repeat knobs scaled down by the same rule for every configuration, so that the whole
// study fits the time budget (docs/accuracy.md, "The fixed small case").
struct StudyScale {
  double box_factor = 1.0;     // box_x_d and box_y_d multiplied by this, (0, 1]
  double window_factor = 1.0;  // threshold_window_s, rate_duration_s, rate_transient_s, (0, 1]
  int max_repeats = 0;         // repeats capped at this; 0 = no cap
};

// The configurations: quick, standard, reference (scaled), then one factor at a time moved from
// the standard value to the quick value and to the reference value. Variations equal to the
// standard are left out.
StudyDefinition default_definition(const StudyScale& scale);

// Throws StudyError naming the field and its allowed range.
void validate_definition(const StudyDefinition& d);

// Keeps only the named configurations (the reference is always kept); StudyError for an
// unknown name, listing the allowed ones.
StudyDefinition select_configs(const StudyDefinition& d, const std::vector<std::string>& names);

const StudyConfig& find_config(const StudyDefinition& d, const std::string& name);

// The calibration campaign one configuration runs (same seed for all: equal bed seeds).
Campaign campaign_of(const StudyDefinition& d, const StudyConfig& c);

nlohmann::json config_to_json(const StudyConfig& c);
nlohmann::json definition_to_json(const StudyDefinition& d);
// Hash of everything that shapes a configuration's result (case + preset + u* rule + seed).
std::string config_hash(const StudyDefinition& d, const StudyConfig& c);

// ---- quantities and errors ----

// The five compared quantities, in this order everywhere (CSV columns, plot panels).
enum Quantity : int { kUStarT = 0, kXi, kMuU, kAlphaMedian, kBetaWidth, kQuantityCount };
const char* quantity_name(int q);   // "u_star_t", "xi", "mu_u", "alpha_median", "beta_width"
const char* quantity_label(int q);  // with units, for tables and plots

struct Quantities {
  double v[kQuantityCount];  // NaN where the data do not determine it
  Quantities();
};

// u*t: mean of the beds' thresholds (m/s); xi: Eq. 13 fit; mu_u: a + b u_eval (m/s);
// alpha median (deg); beta width: std of beta (deg). Throws std::invalid_argument from the fit
// for unusable records; NaN fields where a quantity is undetermined.
Quantities quantities_of(const std::vector<fit::BedRecord>& beds, double u_star_eval_m_s);

// Relative standard error of each quantity by a two-stage bootstrap: physical beds (bed_key)
// resampled, then the take-offs within each bed, and each rate perturbed by its counting error
// (rate_sigma); the fit is redone on each replicate. Replicates where a quantity is undetermined are left out of
// that quantity; NaN if fewer than half remain or fewer than 2 beds.
Quantities bootstrap_relative_se(const std::vector<fit::BedRecord>& beds, double u_star_eval_m_s,
                                 int replicates, std::uint64_t seed);

// |x - ref| / |ref|; NaN if either is NaN or ref == 0.
double relative_error(double x, double ref);

// RMS over the quantities of the finite values; NaN if none is finite.
double combined(const Quantities& e);

// Indices of the Pareto-optimal points (no other point has cost <= and error <= with one of
// them strictly smaller), ordered by increasing cost. Points with a non-finite cost or error
// are never on the front.
std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error);

// The statistical noise floor of an error against the reference: the difference of two
// independent estimates, one at the reference's statistics (relative se s_ref) and one at the
// configuration's (s_cfg), has standard deviation sqrt(s_ref^2 + s_cfg^2). With s_cfg = s_ref
// this is sqrt(2) s_ref, the floor drawn in the plot. NaN inputs give NaN.
double noise_of_difference(double se_ref, double se_cfg);

}  // namespace entrain::cal::study
