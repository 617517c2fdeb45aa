#include "calibrate/study/study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "calibrate/core/campaign_ranges.hpp"
#include "calibrate/core/degrees.hpp"
#include "common/hash.hpp"
#include "common/range.hpp"

namespace entrain::cal::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

AccuracyPreset scaled(const AccuracyPreset& p, const StudyScale& s) {
  AccuracyPreset q = p;
  q.box_x_d *= s.box_factor;
  q.box_y_d *= s.box_factor;
  q.threshold_window_s *= s.window_factor;
  q.rate_duration_s *= s.window_factor;
  q.rate_transient_s *= s.window_factor;
  if (s.max_repeats > 0) q.repeats = std::min(q.repeats, s.max_repeats);
  return q;
}

// One knob of the presets: how to copy it from one preset into another, and how to print it.
struct Knob {
  std::string factor;
  void (*copy)(AccuracyPreset& to, const AccuracyPreset& from);
  std::string (*show)(const AccuracyPreset& p);
};

const std::vector<Knob>& knobs() {
  static const std::vector<Knob> k = {
      {"dt",
       [](AccuracyPreset& t, const AccuracyPreset& f) { t.dt_fraction = f.dt_fraction; },
       [](const AccuracyPreset& p) { return "dt_fraction " + g(p.dt_fraction); }},
      {"box",
       [](AccuracyPreset& t, const AccuracyPreset& f) {
         t.box_x_d = f.box_x_d;
         t.box_y_d = f.box_y_d;
         t.box_z_d = f.box_z_d;
       },
       [](const AccuracyPreset& p) { return "box " + g(p.box_x_d) + "x" + g(p.box_y_d) + "x" + g(p.box_z_d) + " d"; }},
      {"window",
       [](AccuracyPreset& t, const AccuracyPreset& f) {
         t.threshold_window_s = f.threshold_window_s;
         t.rate_duration_s = f.rate_duration_s;
         t.rate_transient_s = f.rate_transient_s;
       },
       [](const AccuracyPreset& p) {
         return "windows " + g(p.threshold_window_s) + "/" + g(p.rate_duration_s) + "/" + g(p.rate_transient_s) + " s";
       }},
      {"repeats",
       [](AccuracyPreset& t, const AccuracyPreset& f) { t.repeats = f.repeats; },
       [](const AccuracyPreset& p) { return "repeats " + std::to_string(p.repeats); }},
      {"frozen",
       [](AccuracyPreset& t, const AccuracyPreset& f) { t.frozen_depth_d = f.frozen_depth_d; },
       [](const AccuracyPreset& p) { return "frozen_depth " + g(p.frozen_depth_d) + " d"; }},
      {"bed",
       [](AccuracyPreset& t, const AccuracyPreset& f) {
         t.insert_height_d = f.insert_height_d;
         t.grains_per_d2 = f.grains_per_d2;
         t.h0_d = f.h0_d;
       },
       [](const AccuracyPreset& p) {
         return "bed insert " + g(p.insert_height_d) + " d, " + g(p.grains_per_d2) + " grains/d^2, H0 " + g(p.h0_d) + " d";
       }},
      {"tol",
       [](AccuracyPreset& t, const AccuracyPreset& f) { t.threshold_rel_tol = f.threshold_rel_tol; },
       [](const AccuracyPreset& p) { return "threshold_rel_tol " + g(p.threshold_rel_tol); }},
  };
  return k;
}

// The shared field helpers throw common::FieldError; the study's callers see a StudyError
// "field must be in ...", as for the study's other checks.
template <class F>
void as_study_error(F&& check) {
  try {
    check();
  } catch (const common::FieldError& e) {
    throw StudyError(e.where() + " " + e.message());
  }
}

void check_scale(const StudyScale& scale) {
  const common::Range fraction = common::Range::open_closed(0.0, 1.0);
  common::check_range("box_factor", scale.box_factor, fraction);
  common::check_range("window_factor", scale.window_factor, fraction);
  if (scale.max_repeats < 0 || scale.max_repeats > 1000)
    throw StudyError("max_repeats must be in [0, 1000] (0 = no cap), got " + std::to_string(scale.max_repeats));
}

// The fixed case, with the campaign's rules (campaign_of() turns it into a campaign).
void check_case(const StudyCase& c) {
  common::check_range("case.diameter_um", c.diameter_m * 1e6, case_ranges::kDiameter_um, "um");
  check_grain_density("case.material.density_kg_m3", c.material.density_kg_m3);
  common::check_range("case.cohesion_G", c.cohesion_G, case_ranges::kCohesion_G);
  common::check_range("case.u_star_eval_m_s", c.u_star_eval_m_s, common::Range::open_closed(0.0, 10.0));
  if (c.u_star_factors.size() < 2)
    throw StudyError("case.u_star_factors must hold at least 2 factors (mu_u = a + b u* needs two u*), got " +
                     std::to_string(c.u_star_factors.size()));
  for (double f : c.u_star_factors) common::check_range("case.u_star_factors[]", f, case_ranges::kUStarFactor);
}

// The name of configuration i: unique, and usable as a directory name.
void check_config_name(const StudyDefinition& d, std::size_t i) {
  const StudyConfig& k = d.configs[i];
  if (k.name.empty() || k.name.size() > 63) throw StudyError("configs[" + std::to_string(i) + "].name must be 1 to 63 characters");
  for (char ch : k.name)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-' || ch == '.'))
      throw StudyError("configs[" + std::to_string(i) + "].name must use only [a-z0-9.-], got \"" + k.name + "\"");
  for (std::size_t j = 0; j < i; ++j)
    if (d.configs[j].name == k.name) throw StudyError("configs[" + std::to_string(i) + "].name duplicates \"" + k.name + "\"");
}

// A configuration's preset, with the ranges a campaign's overrides have.
void check_preset(const StudyConfig& k) {
  namespace r = preset_ranges;
  const AccuracyPreset& p = k.preset;
  const std::string f = "configs[" + k.name + "].";
  common::check_range(f + "dt_fraction", p.dt_fraction, r::kDtFraction);
  common::check_range(f + "box_x_d", p.box_x_d, r::kBox_d);
  common::check_range(f + "box_y_d", p.box_y_d, r::kBox_d);
  common::check_range(f + "box_z_d", p.box_z_d, r::kBox_d);
  common::check_range(f + "threshold_window_s", p.threshold_window_s, r::kWindow_s);
  common::check_range(f + "rate_duration_s", p.rate_duration_s, r::kWindow_s);
  common::check_range(f + "rate_transient_s", p.rate_transient_s, common::Range::closed(0.0, p.rate_duration_s));
  if (p.repeats < r::kRepeatsMin || p.repeats > r::kRepeatsMax)
    throw StudyError(f + "repeats must be in [1, 1000], got " + std::to_string(p.repeats));
}

}  // namespace

Quantities::Quantities() {
  for (double& x : v) x = kNaN;
}

StudyDefinition default_definition(const StudyScale& scale) {
  as_study_error([&] { check_scale(scale); });
  const AccuracyPreset q = scaled(preset_by_name("quick"), scale);
  const AccuracyPreset s = scaled(preset_by_name("standard"), scale);
  const AccuracyPreset r = scaled(preset_by_name("reference"), scale);
  StudyDefinition d;
  d.configs.push_back({"quick", "preset", "quick preset", q});
  d.configs.push_back({"standard", "preset", "standard preset", s});
  d.configs.push_back({"reference", "preset", "reference preset", r});
  d.configs.push_back({"production", "preset", "production preset",
                       scaled(preset_by_name("production"), scale)});
  for (const Knob& k : knobs()) {
    for (const auto& [tag, from] : {std::pair<std::string, const AccuracyPreset*>{"quick", &q}, {"ref", &r}}) {
      AccuracyPreset v = s;
      k.copy(v, *from);
      if (k.show(v) == k.show(s)) continue;  // this preset shares the standard value
      v.name = "standard";
      d.configs.push_back({k.factor + "-" + tag, k.factor, k.show(s) + " -> " + k.show(v), v});
    }
  }
  return d;
}

void validate_definition(const StudyDefinition& d) {
  as_study_error([&] { check_case(d.case_spec); });
  if (d.bootstrap_replicates < 20 || d.bootstrap_replicates > 100000)
    throw StudyError("bootstrap_replicates must be in [20, 100000], got " + std::to_string(d.bootstrap_replicates));
  if (d.configs.empty()) throw StudyError("configs must not be empty");
  bool has_ref = false;
  for (std::size_t i = 0; i < d.configs.size(); ++i) {
    check_config_name(d, i);
    as_study_error([&] { check_preset(d.configs[i]); });
    has_ref = has_ref || d.configs[i].name == d.reference;
  }
  if (!has_ref) throw StudyError("reference \"" + d.reference + "\" is not one of the configs");
}

StudyDefinition select_configs(const StudyDefinition& d, const std::vector<std::string>& names) {
  StudyDefinition out = d;
  out.configs.clear();
  for (const std::string& n : names) {
    bool found = false;
    for (const StudyConfig& c : d.configs) found = found || c.name == n;
    if (!found) {
      std::string list;
      for (const StudyConfig& c : d.configs) list += (list.empty() ? "" : ", ") + c.name;
      throw StudyError("unknown configuration \"" + n + "\" (allowed: " + list + ")");
    }
  }
  for (const StudyConfig& c : d.configs)
    if (c.name == d.reference || std::find(names.begin(), names.end(), c.name) != names.end()) out.configs.push_back(c);
  return out;
}

const StudyConfig& find_config(const StudyDefinition& d, const std::string& name) {
  for (const StudyConfig& c : d.configs)
    if (c.name == name) return c;
  throw StudyError("no configuration named \"" + name + "\"");
}

Campaign campaign_of(const StudyDefinition& d, const StudyConfig& c) {
  // Through the campaign parser, so that the configuration is validated exactly as a campaign
  // file with this preset and these overrides would be.
  nlohmann::json over = preset_to_json(c.preset);
  over.erase("preset");
  over.erase("repeats");
  const StudyCase& k = d.case_spec;
  const nlohmann::json j = {
      {"format", "entrain-campaign"},
      {"version", 1},
      {"name", "study-" + c.name},
      {"description", "accuracy study configuration " + c.name + ": " + c.description},
      {"materials", {{{"name", k.material.name}, {"density_kg_m3", k.material.density_kg_m3}}}},
      {"diameters_um", {k.diameter_m * 1e6}},
      {"cohesions_G", {k.cohesion_G}},
      {"u_star", {{"relative_to_threshold", k.u_star_factors}}},
      {"repeats", c.preset.repeats},
      {"seed", k.seed},
      {"accuracy", {{"preset", c.preset.name}, {"overrides", over}}},
      {"fit", {{"bootstrap_replicates", 0}}}};  // the study fits the records itself
  try {
    return parse_campaign(j);
  } catch (const CampaignError& e) {
    throw StudyError("configuration \"" + c.name + "\": " + e.what());
  }
}

nlohmann::json config_to_json(const StudyConfig& c) {
  return {{"name", c.name}, {"factor", c.factor}, {"description", c.description}, {"preset", preset_to_json(c.preset)}};
}

nlohmann::json definition_to_json(const StudyDefinition& d) {
  const StudyCase& c = d.case_spec;
  nlohmann::json cfg = nlohmann::json::array();
  for (const StudyConfig& k : d.configs) cfg.push_back(config_to_json(k));
  return {{"format", "entrain-accuracy-study"},
          {"version", 1},
          {"case",
           {{"material", c.material.name},
            {"density_kg_m3", c.material.density_kg_m3},
            {"diameter_m", c.diameter_m},
            {"cohesion_G", c.cohesion_G},
            {"u_star_factors", c.u_star_factors},
            {"seed", c.seed},
            {"u_star_eval_m_s", c.u_star_eval_m_s}}},
          {"reference", d.reference},
          {"bootstrap_replicates", d.bootstrap_replicates},
          {"bootstrap_seed", d.bootstrap_seed},
          {"configs", cfg}};
}

std::string config_hash(const StudyDefinition& d, const StudyConfig& c) {
  nlohmann::json j = definition_to_json(d);
  j.erase("configs");
  j.erase("reference");
  j["config"] = config_to_json(c);
  j["config"].erase("description");
  j["campaign_hash"] = campaign_hash(campaign_of(d, c));
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(common::fnv1a64("entrain-study-v2 (two-stage bootstrap)\n" + j.dump())));
  return buf;
}

const char* quantity_name(int q) {
  static const char* n[] = {"u_star_t", "xi", "mu_u", "alpha_median", "beta_width"};
  return (q >= 0 && q < kQuantityCount) ? n[q] : "?";
}

const char* quantity_label(int q) {
  static const char* n[] = {"u*t [m/s]", "xi [-]", "mu_u at u*_eval [m/s]", "alpha median [deg]", "beta width [deg]"};
  return (q >= 0 && q < kQuantityCount) ? n[q] : "?";
}

Quantities quantities_of(const std::vector<fit::BedRecord>& beds, double u_star_eval_m_s) {
  Quantities q;
  double sum = 0.0;
  std::size_t n = 0;
  for (const fit::BedRecord& b : beds)
    if (b.threshold_found) {
      sum += b.u_star_t_m_s;
      ++n;
    }
  if (n > 0) q.v[kUStarT] = sum / static_cast<double>(n);
  fit::FitOptions o;
  o.bootstrap_replicates = 0;
  const fit::SchemeFit f = fit::fit_scheme(beds, o);
  if (f.materials.size() != 1)
    throw std::invalid_argument("accuracy study: the records hold " + std::to_string(f.materials.size()) +
                                " materials; the study case has one");
  const fit::MaterialFit& m = f.materials.front();
  q.v[kXi] = m.xi.value;
  q.v[kMuU] = m.speed_median_a.value + m.speed_median_b.value * u_star_eval_m_s;
  q.v[kAlphaMedian] = m.alpha_median_rad.value * kDegPerRad;
  q.v[kBetaWidth] = m.beta_std_rad.value * kDegPerRad;
  for (double& x : q.v)
    if (!std::isfinite(x)) x = kNaN;
  return q;
}

Quantities bootstrap_relative_se(const std::vector<fit::BedRecord>& beds, double u_star_eval_m_s,
                                 int replicates, std::uint64_t seed) {
  Quantities se;
  std::map<std::string, std::vector<std::size_t>> units_map;
  for (std::size_t i = 0; i < beds.size(); ++i)
    units_map[beds[i].bed_key.empty() ? "#" + std::to_string(i) : beds[i].bed_key].push_back(i);
  if (units_map.size() < 2 || replicates < 2) return se;
  std::vector<std::vector<std::size_t>> units;
  for (auto& [k, v] : units_map) units.push_back(v);
  const Quantities point = quantities_of(beds, u_star_eval_m_s);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, units.size() - 1);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<std::vector<double>> reps(kQuantityCount);
  for (int r = 0; r < replicates; ++r) {
    std::vector<fit::BedRecord> sample;
    for (std::size_t k = 0; k < units.size(); ++k) {
      const std::size_t u = pick(rng);
      for (std::size_t i : units[u]) {
        fit::BedRecord b = beds[i];
        b.repeat = static_cast<int>(sample.size());  // resampled beds are distinct beds
        b.bed_key += "#" + std::to_string(k);
        // Second stage: the grains of a bed are a sample too. With few beds the bed stage alone
        // has almost no distinct resamples (2 beds: 3) and misses the take-off sampling error,
        // so the take-offs are resampled within each bed and each rate gets its counting error.
        for (fit::RatePoint& p : b.rates) {
          if (!p.takeoffs.empty()) {
            std::uniform_int_distribution<std::size_t> pt(0, p.takeoffs.size() - 1);
            std::vector<fit::Takeoff> t;
            t.reserve(p.takeoffs.size());
            for (std::size_t m = 0; m < p.takeoffs.size(); ++m) t.push_back(p.takeoffs[pt(rng)]);
            p.takeoffs = std::move(t);
          }
          if (p.rate_sigma_per_m2_s > 0.0)
            p.rate_per_m2_s = std::max(0.0, p.rate_per_m2_s + p.rate_sigma_per_m2_s * gauss(rng));
        }
        sample.push_back(std::move(b));
      }
    }
    Quantities q;
    try {
      q = quantities_of(sample, u_star_eval_m_s);
    } catch (const std::invalid_argument&) {
      continue;  // a degenerate replicate determines nothing
    }
    for (int j = 0; j < kQuantityCount; ++j)
      if (std::isfinite(q.v[j])) reps[j].push_back(q.v[j]);
  }
  for (int j = 0; j < kQuantityCount; ++j) {
    const std::vector<double>& v = reps[j];
    if (v.size() * 2 < static_cast<std::size_t>(replicates) || v.size() < 2 || !std::isfinite(point.v[j]) ||
        point.v[j] == 0.0)
      continue;
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    se.v[j] = std::sqrt(ss / static_cast<double>(v.size() - 1)) / std::fabs(point.v[j]);
  }
  return se;
}

double relative_error(double x, double ref) {
  if (!std::isfinite(x) || !std::isfinite(ref) || ref == 0.0) return kNaN;
  return std::fabs(x - ref) / std::fabs(ref);
}

double combined(const Quantities& e) {
  double ss = 0.0;
  int n = 0;
  for (double x : e.v)
    if (std::isfinite(x)) {
      ss += x * x;
      ++n;
    }
  return n > 0 ? std::sqrt(ss / n) : kNaN;
}

std::vector<std::size_t> pareto_front(const std::vector<double>& cost, const std::vector<double>& error) {
  if (cost.size() != error.size())
    throw std::invalid_argument("pareto_front: cost and error differ in length (" + std::to_string(cost.size()) +
                                " vs " + std::to_string(error.size()) + ")");
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < cost.size(); ++i)
    if (std::isfinite(cost[i]) && std::isfinite(error[i])) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return cost[a] != cost[b] ? cost[a] < cost[b] : (error[a] != error[b] ? error[a] < error[b] : a < b);
  });
  // Sweep by increasing cost: a point is on the front iff it beats every cheaper point's error.
  std::vector<std::size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i : idx)
    if (error[i] < best) {
      front.push_back(i);
      best = error[i];
    }
  return front;
}

double noise_of_difference(double se_ref, double se_cfg) {
  if (!std::isfinite(se_ref) || !std::isfinite(se_cfg)) return kNaN;
  return std::sqrt(se_ref * se_ref + se_cfg * se_cfg);
}

}  // namespace entrain::cal::study
