#include "calibrate/core/scheme_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>
#include <stdexcept>

#include "calibrate/core/degrees.hpp"
#include "calibrate/fit/published_thresholds.hpp"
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
  o.select_forms = true;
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

// The parts of a material every form shares: constants, cohesion, the lognormal take-off speed
// and angles (material_json_v2 adds the threshold and rate forms and replaces the shapes the
// fit selected).
json material_json(const fit::MaterialFit& m, const fit::FitOptions& o) {
  const std::string& n = m.material;
  json mj;
  mj["constants"] = {{"particle_density_kg_m3", m.density_kg_m3},
                     {"air_density_kg_m3", o.rho_f_kg_m3},
                     {"gravity_m_s2", o.g_m_s2},
                     {"air_kinematic_viscosity_m2_s", common::kAirKinematicViscosity_m2_s}};
  mj["cohesion"] = {{"rule", "F_phi_over_d"}, {"default_F_phi_over_weight", 0.0}};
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

// ---- version 2: the selected forms ------------------------------------------------------------

const fit::Estimate& param(const fit::FormCandidate& c, const std::string& name) {
  if (const fit::Estimate* e = c.parameter(name)) return *e;
  throw std::runtime_error("cannot write the scheme: form " + c.form + " has no parameter " + name);
}

// The selected form's name; the seed's where the fit made no selection.
std::string selected_form(const fit::MaterialFit& m, fit::Law law, const char* seed) {
  return m.forms.laws.empty() ? seed : m.forms.selected(law).form;
}

// Whether a law is written in the seed's form from the seed-form fit: the fit made no selection,
// or its candidates are undetermined (a material of an incomplete store with too few beds),
// which leaves the seed's form selected without parameters of its own.
bool seed_form_fit_written(const fit::MaterialFit& m, fit::Law law) {
  return m.forms.laws.empty() || !m.forms.selected(law).identifiable;
}

// The threshold table's determined nodes (fit: threshold_table_model): where each sits and its
// threshold with its interval (the count n of a node's beds is not kept).
json threshold_table_v2(const std::string& material, const fit::FormCandidate& c) {
  json nodes = json::array();
  for (std::size_t i = 0, n = c.table_nodes(); i < n; ++i) {
    const std::string at = "nodes/" + std::to_string(i) + "/";
    fit::Estimate ut = param(c, at + "u_star_t_m_s");
    if (!std::isfinite(ut.value)) continue;
    ut.samples = 0;
    nodes.push_back({{"d_m", param(c, at + "d_m").value},
                     {"F_phi_over_weight", param(c, at + "cohesion_G").value},
                     {"u_star_t_m_s", fitted(material, "a threshold table node's threshold", ut)}});
  }
  return {{"form", c.form}, {"nodes", nodes}};
}

json threshold_v2(const fit::MaterialFit& m) {
  if (seed_form_fit_written(m, fit::Law::threshold)) {
    json an = fitted(m.material, "A_N", m.A_N);
    an["form"] = "sqrt";
    return {{"form", "jia-wang-eq12"}, {"A_N", an}};
  }
  const fit::FormCandidate& c = m.forms.selected(fit::Law::threshold);
  if (c.form == "threshold-table") return threshold_table_v2(m.material, c);
  json an = fitted(m.material, "A_N", param(c, "A_N"));
  an["form"] = "sqrt";
  if (c.form == "jia-wang-eq12") return {{"form", c.form}, {"A_N", an}};
  const bool diameter_power = c.form == "eq12-diameter-power" || c.form == "eq12-diameter-powers";
  const bool diameter_powers = c.form == "eq12-diameter-powers";
  // A campaign with one non-zero cohesion level fixes n_phi at 1 (Eq. 12's exponent): k is then
  // one less.
  const bool n_fitted = c.k == (diameter_powers ? 6 : (diameter_power ? 5 : 4));
  json t{{"form", c.form},
         {"A_N", an},
         {"c_phi", fitted(m.material, "c_phi", param(c, "c_phi"))},
         {"n_phi", n_fitted ? fitted(m.material, "n_phi", param(c, "n_phi")) : json(param(c, "n_phi").value)}};
  if (diameter_power) t["p_d"] = fitted(m.material, "p_d", param(c, "p_d"));
  if (diameter_powers) t["p_d0"] = fitted(m.material, "p_d0", param(c, "p_d0"));
  return t;
}

// The power table's determined nodes (fit: rate_table_model): where each sits, its rate at the
// threshold and its power, with their intervals (the count n of a node's points is not kept).
json rate_table_v2(const std::string& material, const fit::FormCandidate& c) {
  json nodes = json::array();
  for (std::size_t i = 0, n = c.table_nodes(); i < n; ++i) {
    const std::string at = "nodes/" + std::to_string(i) + "/";
    fit::Estimate n_t = param(c, at + "rate_at_threshold_per_m2_s"), b = param(c, at + "exponent");
    if (!std::isfinite(n_t.value) || !std::isfinite(b.value)) continue;
    n_t.samples = b.samples = 0;
    nodes.push_back({{"d_m", param(c, at + "d_m").value},
                     {"threshold_over_sqrt_gd", param(c, at + "threshold_over_sqrt_gd").value},
                     {"rate_at_threshold_per_m2_s", fitted(material, "a rate table node's rate at the threshold", n_t)},
                     {"exponent", fitted(material, "a rate table node's power", b)}});
  }
  return {{"form", c.form}, {"nodes", nodes}};
}

json rate_v2(const fit::MaterialFit& m) {
  if (seed_form_fit_written(m, fit::Law::rate)) return {{"form", "shao-2008-eq13"}, {"xi", fitted(m.material, "xi", m.xi)}};
  const fit::FormCandidate& c = m.forms.selected(fit::Law::rate);
  if (c.form == "shao-2008-eq13") return {{"form", c.form}, {"xi", fitted(m.material, "xi", param(c, "xi"))}};
  if (c.form == "power-table") return rate_table_v2(m.material, c);
  json r{{"form", c.form}, {"xi", fitted(m.material, "xi", param(c, "xi"))}, {"m", fitted(m.material, "m", param(c, "m"))}};
  if (c.form == "eq13-threshold-power") r["q"] = fitted(m.material, "q", param(c, "q"));
  return r;
}

json speed_v2(const fit::MaterialFit& m, const json& v1) {
  if (selected_form(m, fit::Law::takeoff_speed, "lognormal") == "lognormal") return v1;
  const fit::FormCandidate& c = m.forms.selected(fit::Law::takeoff_speed);
  json j = v1;
  j["distribution"] = "weibull";
  j["location"]["a_m_s"] = fitted(m.material, "take-off speed intercept a", param(c, "a_m_s"));
  j["location"]["b"] = fitted(m.material, "take-off speed slope b", param(c, "b"));
  j["spread"] = {{"rule", "constant_shape"}, {"shape_k", fitted(m.material, "speed shape_k", param(c, "shape_k"))}};
  return j;
}

json alpha_v2(const fit::MaterialFit& m, const json& v1) {
  if (selected_form(m, fit::Law::takeoff_angle_alpha, "lognormal") == "lognormal") return v1;
  const fit::FormCandidate& c = m.forms.selected(fit::Law::takeoff_angle_alpha);
  return {{"distribution", "weibull"},
          {"parameterization", "scale_shape"},
          {"scale_deg", fitted(m.material, "alpha scale", param(c, "scale_rad"), kDegPerRad)},
          {"shape_k", fitted(m.material, "alpha shape_k", param(c, "shape_k"))}};
}

// One axis of the domain: {"min", "max"} and, where the axis has levels, "levels".
json domain_axis(const fit::DomainAxis& a) {
  json j{{"min", a.lo}, {"max", a.hi}};
  if (!a.levels.empty()) j["levels"] = a.levels;
  return j;
}

// Where the material's fit holds (fit::calibrated_domain): the campaign's diameters and
// cohesions, and the u* / u*t and u* of its rate runs; null where the beds measured nothing.
json domain_json(const fit::MaterialFit& m, const Campaign& c) {
  const fit::CalibratedDomain& d = m.domain;
  if (!d.diameter_m.measured()) return nullptr;
  json j{{"source", "campaign \"" + c.name + "\" (" + c.accuracy.name + " preset): " + std::to_string(d.beds) +
                        " beds with a threshold, " + std::to_string(d.rate_runs) +
                        " rate runs above their bed's threshold (u*/u*t over that threshold)"},
         {"diameter_m", domain_axis(d.diameter_m)},
         {"F_phi_over_weight", domain_axis(d.cohesion_G)}};
  if (d.u_star_over_threshold.measured()) j["u_star_over_threshold"] = domain_axis(d.u_star_over_threshold);
  if (d.u_star_m_s.measured()) j["u_star_m_s"] = domain_axis(d.u_star_m_s);
  return j;
}

// A material in version 2 spelling: named forms, the selected ones, the reference height and
// the calibrated domain.
json material_json_v2(const fit::MaterialFit& m, const Campaign& c, const fit::FitOptions& o, double height_d) {
  json mj = material_json(m, o);
  mj["threshold"] = threshold_v2(m);
  mj["rate"] = rate_v2(m);
  mj["takeoff_speed"] = speed_v2(m, mj["takeoff_speed"]);
  mj["takeoff_angle_alpha"] = alpha_v2(m, mj["takeoff_angle_alpha"]);
  mj["launch_reference_height_d"] = height_d;
  const json dom = domain_json(m, c);
  if (!dom.is_null()) mj["domain"] = dom;
  return mj;
}

// The notes on the forms: each law's candidates and why the written one was chosen.
std::vector<std::string> form_notes(const fit::MaterialFit& m) {
  std::vector<std::string> out;
  for (const fit::LawSelection& ls : m.forms.laws) {
    std::string s = m.material + ": ";
    for (std::size_t j = 0; j < ls.candidates.size(); ++j) {
      const fit::FormCandidate& c = ls.candidates[j];
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s%s (AIC %.4g, held-out %.4g)", j ? ", " : "", c.form.c_str(), c.aic,
                    c.heldout_bed);
      s += buf;
    }
    out.push_back(s + "; " + ls.reason + " (held-out: " + ls.heldout_measure + ").");
  }
  return out;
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

// The campaign's cohesionless thresholds against the published curves
// (fit/published_thresholds.hpp): per (material, d) the bed mean, and each curve's value and the
// DEM's ratio to it, so that the file says how far its thresholds lie from wind-tunnel data
// (docs/physics.md, "Thresholds against data").
json thresholds_vs_published(const fit::SchemeFit& f, const Campaign& c, const std::vector<CaseResult>& results) {
  ThresholdAir air;
  air.density_kg_m3 = f.options.rho_f_kg_m3;
  air.gravity_m_s2 = f.options.g_m_s2;
  json out = json::array();
  for (const MaterialSpec& m : c.materials)
    for (double d : c.diameters_m) {
      double sum = 0.0;
      int n = 0;
      for (const CaseResult& r : results)
        if (r.material == m.name && r.diameter_m == d && r.cohesion_G == 0.0 && r.threshold_found) {
          sum += r.u_star_t_m_s;
          ++n;
        }
      if (n == 0) continue;
      const double dem = sum / n;
      json curves = json::object();
      for (const PublishedThreshold& p : published_thresholds()) {
        const double u = p.threshold_m_s(d, m.density_kg_m3, air);
        curves[p.key] = {{"value_m_s", u}, {"dem_over_curve", u > 0.0 ? dem / u : 0.0}};
      }
      out.push_back({{"material", m.name}, {"diameter_um", d * 1e6}, {"beds", n}, {"dem_m_s", dem}, {"curves", curves}});
    }
  return out;
}

// One note per material: its cohesionless thresholds over Iversen & White's (1982) curve.
std::vector<std::string> published_notes(const json& vs) {
  std::map<std::string, std::string> by_material;
  for (const json& e : vs) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%.3g at %g um", by_material.count(e["material"]) ? ", " : "",
                  e["curves"]["iversen_white_1982_m_s"]["dem_over_curve"].get<double>(), e["diameter_um"].get<double>());
    by_material[e["material"]] += buf;
  }
  std::vector<std::string> notes;
  for (const auto& [m, text] : by_material)
    notes.push_back(m + ": the DEM's cohesionless u*t over Iversen & White's (1982) measured curve: " + text +
                    " (provenance.settings.thresholds_vs_published; docs/physics.md, \"Thresholds against data\").");
  return notes;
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
                {"runner", results.empty() ? "" : results.front().runner},
                {"thresholds_vs_published", thresholds_vs_published(f, c, results)}};
  json seeds = json::array();
  seeds.push_back(c.seed);
  for (std::uint64_t s : seeds_set) seeds.push_back(s);
  return {{"producer", info.producer}, {"date", info.date_utc}, {"settings", settings}, {"seeds", seeds}};
}

}  // namespace

double launch_reference_height_d(const std::vector<CaseResult>& results, const std::string& material) {
  // The DEM's take-off criterion (the centre's height above H_bed, in d) of the material's cases;
  // results written before the field was recorded carry the seed's 1 d.
  for (const CaseResult& r : results)
    if (r.material == material && std::isfinite(r.takeoff_criterion_height_d) && r.takeoff_criterion_height_d >= 0.0)
      return r.takeoff_criterion_height_d;
  return 1.0;
}

json scheme_json(const fit::SchemeFit& f, const Campaign& c, const std::vector<CaseResult>& results,
                 const SchemeWriteInfo& info, SchemeForms forms) {
  // Where every material keeps the seed's forms and the seed's 1 d, the scheme is the seed-form
  // fit itself (A_N and xi of fit_scheme, no form notes), as the version 1 files were; otherwise
  // each material has the forms selected (or, for SchemeForms::seed, the seed's candidates) and
  // the notes on their selection.
  bool named_forms = false;
  for (const fit::MaterialFit& m : f.materials)
    named_forms = named_forms || (forms == SchemeForms::selected && !m.forms.laws.empty() && !m.forms.seed_forms_only()) ||
                  launch_reference_height_d(results, m.material) != 1.0;
  json mats = json::object();
  std::vector<std::string> notes = method_notes();
  for (const fit::MaterialFit& m : f.materials) {
    fit::MaterialFit shown = m;
    if (!named_forms) shown.forms.laws.clear();
    if (forms == SchemeForms::seed)
      for (fit::LawSelection& ls : shown.forms.laws) ls.selected = 0;
    mats[m.material] = material_json_v2(shown, c, f.options, launch_reference_height_d(results, m.material));
    for (const std::string& n : form_notes(shown)) notes.push_back(n);
    notes.push_back(material_note(m));
  }
  const json prov = provenance_json(f, c, results, info);
  for (const std::string& n : published_notes(prov["settings"]["thresholds_vs_published"])) notes.push_back(n);
  return json{{"format", "entrain-scheme"},
              {"version", 2},
              {"name", "calibrated-" + c.name},
              {"description", "Entrainment scheme fitted by entrain-calibrate to the DEM campaign \"" + c.name +
                                  "\" (" + c.accuracy.name + " preset). " + c.description},
              {"provenance", prov},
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
