#include "calibrate/core/scheme_writer.hpp"

#include <cmath>
#include <ctime>
#include <set>
#include <stdexcept>

#include "calibrate/core/degrees.hpp"
#include "common/constants.hpp"
#include "entrain/entrain.h"

#ifndef ENTRAIN_CALIBRATE_VERSION
#define ENTRAIN_CALIBRATE_VERSION "0.0.0"
#endif

namespace entrain::cal {
namespace {

using nlohmann::json;

// A fitted value object; the interval only when it is finite and holds the value (the format
// requires lo <= value <= hi), the count only when >= 1.
json fitted(const std::string& material, const char* what, const fit::Estimate& e, double scale = 1.0) {
  if (!std::isfinite(e.value))
    throw std::runtime_error("cannot write the scheme: material \"" + material + "\": " + what +
                             " is undetermined by the results (too few beds, u* levels or take-offs)");
  json j{{"value", e.value * scale}};
  double lo = e.ci.lo * scale, hi = e.ci.hi * scale;
  if (lo > hi) std::swap(lo, hi);
  if (std::isfinite(lo) && std::isfinite(hi) && lo <= e.value * scale && e.value * scale <= hi)
    j["ci95"] = {lo, hi};
  if (e.samples >= 1) j["n"] = e.samples;
  return j;
}

}  // namespace

std::string calibrate_version() { return ENTRAIN_CALIBRATE_VERSION; }

std::string utc_now_iso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

fit::FitOptions fit_options_of(const Campaign& c) {
  fit::FitOptions o;
  o.bootstrap_replicates = c.fit.bootstrap_replicates;
  o.bootstrap_seed = c.fit.bootstrap_seed;
  return o;
}

namespace {

// How each value was fitted, for the scheme's notes (docs/calibration.md).
std::vector<std::string> method_notes() {
  return {
      "Fitted by entrain-calibrate from DEM runs; 95% intervals are percentile intervals of a "
      "bootstrap over beds (whole beds resampled, never single grains), expanded for the number of "
      "beds (Hesterberg); n is the number of samples behind each value (docs/calibration.md).",
      "A_N: least squares of u*t = A_N x over every bed with a threshold, x the Eq. 12 regressor with "
      "gamma = F_phi / d, weights 1/x^2 (the mean of u*t / x), all diameters and cohesions pooled.",
      "xi: least squares of N_e d^3 = xi u* (1 - u*t^2/u*^2) over every rate point above its bed's own "
      "measured threshold (Eq. 13).",
      "Take-off speed: lognormal MLE per (d, cohesion, u* level) group; the group medians are fitted by "
      "median = a + b u* (weights n); sigma_ln is the log-width about that line.",
      "alpha: lognormal MLE of all take-offs with alpha > 0, alpha = atan2(w, u); beta = atan(v/u): "
      "normal MLE."};
}

// One material of the scheme: constants, threshold, cohesion, rate, take-off speed and angles.
json material_json(const fit::MaterialFit& m, const fit::FitOptions& o) {
  const std::string& n = m.material;
  json mj;
  mj["constants"] = {{"particle_density_kg_m3", m.density_kg_m3},
                     {"air_density_kg_m3", o.rho_f_kg_m3},
                     {"gravity_m_s2", o.g_m_s2},
                     {"air_kinematic_viscosity_m2_s", common::kAirKinematicViscosity_m2_s}};
  json an = fitted(n, "A_N", m.A_N);
  an["form"] = "sqrt";
  mj["threshold"] = {{"law", "shao_lu_2000"}, {"A_N", an}};
  mj["cohesion"] = {{"rule", "F_phi_over_d"}, {"default_F_phi_over_weight", 0.0}};
  mj["rate"] = {{"law", "shao_2008"}, {"xi", fitted(n, "xi", m.xi)}};
  mj["takeoff_speed"] = {
      {"distribution", "lognormal"},
      {"location", {{"statistic", "median"},
                    {"a_m_s", fitted(n, "take-off speed intercept a", m.speed_median_a)},
                    {"b", fitted(n, "take-off speed slope b", m.speed_median_b)}}},
      {"spread", {{"rule", "constant_sigma_ln"},
                  {"sigma_ln", fitted(n, "take-off speed sigma_ln", m.speed_sigma_ln)}}}};
  mj["takeoff_angle_alpha"] = {{"distribution", "lognormal"},
                               {"parameterization", "median_sigma_ln"},
                               {"median_deg", fitted(n, "alpha median", m.alpha_median_rad, kDegPerRad)},
                               {"sigma_ln", fitted(n, "alpha sigma_ln", m.alpha_sigma_ln)}};
  mj["lateral_angle_beta"] = {{"distribution", "normal"},
                              {"mean_deg", fitted(n, "beta mean", m.beta_mean_rad, kDegPerRad)},
                              {"std_deg", fitted(n, "beta std", m.beta_std_rad, kDegPerRad)}};
  return mj;
}

// The note on what a material's fit rests on.
std::string material_note(const fit::MaterialFit& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %zu case results on %zu beds, %zu without a threshold; goodness of fit (KS p, "
                "parameters estimated, so conservative): speed %.3g, alpha %.3g, beta %.3g; %zu take-offs "
                "with alpha <= 0 left out of the alpha fit.",
                m.material.c_str(), m.beds, m.physical_beds, m.beds_without_threshold, m.speed_sigma_ln.ks_p,
                m.alpha_median_rad.ks_p, m.beta_std_rad.ks_p, m.alpha_excluded);
  return buf;
}

// The provenance: producer, date, the campaign and fit settings, and every seed used.
json provenance_json(const fit::SchemeFit& f, const Campaign& c, const std::vector<CaseResult>& results,
                     const SchemeWriteInfo& info) {
  std::set<std::uint64_t> seeds_set;
  for (const CaseResult& r : results) {
    seeds_set.insert(r.bed_seed);
    seeds_set.insert(r.run_seed);
  }
  json settings{{"campaign", campaign_to_json(c)},
                {"campaign_hash", info.campaign_hash},
                {"campaign_file", info.campaign_path.empty() ? "(embedded quick campaign)" : info.campaign_path},
                {"preset", c.accuracy.name},
                {"cases", results.size()},
                {"bootstrap_replicates", f.options.bootstrap_replicates},
                {"bootstrap_seed", f.options.bootstrap_seed},
                {"bootstrap_failed_replicates", f.bootstrap_failed},
                {"runner", results.empty() ? "" : results.front().runner}};
  json seeds = json::array();
  seeds.push_back(c.seed);
  for (std::uint64_t s : seeds_set) seeds.push_back(s);
  return {{"producer", info.producer}, {"date", info.date_utc}, {"settings", settings}, {"seeds", seeds}};
}

}  // namespace

json scheme_json(const fit::SchemeFit& f, const Campaign& c, const std::vector<CaseResult>& results,
                 const SchemeWriteInfo& info) {
  json mats = json::object();
  std::vector<std::string> notes = method_notes();
  for (const fit::MaterialFit& m : f.materials) {
    mats[m.material] = material_json(m, f.options);
    notes.push_back(material_note(m));
  }
  return json{{"format", "entrain-scheme"},
              {"version", 1},
              {"name", "calibrated-" + c.name},
              {"description", "Entrainment scheme fitted by entrain-calibrate to the DEM campaign \"" + c.name +
                                  "\" (" + c.accuracy.name + " preset). " + c.description},
              {"provenance", provenance_json(f, c, results, info)},
              {"notes", notes},
              {"materials", mats}};
}

std::string validate_with_runtime(const std::string& text) {
  entrain_scheme* s = nullptr;
  entrain_error err{};
  const entrain_status st = entrain_scheme_load_buffer(text.data(), text.size(), &s, &err);
  entrain_scheme_free(s);
  if (st == ENTRAIN_OK) return "";
  return std::string(entrain_status_name(st)) + " at \"" + err.json_pointer + "\": " + err.message;
}

}  // namespace entrain::cal
