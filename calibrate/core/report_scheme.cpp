// The report's "Calibrated domain" (what the written scheme states), "Scheme vs DEM" (every
// campaign point, the DEM's measurement beside the scheme's prediction through libentrain) and
// "Form comparison" (each candidate form's fit and held-out error).
#include "calibrate/core/report_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "calibrate/core/scheme_domain.hpp"
#include "calibrate/core/scheme_writer.hpp"
#include "calibrate/fit/form_select.hpp"
#include "calibrate/fit/stats.hpp"
#include "entrain/entrain.h"

namespace entrain::cal::report_parts {


double sample_std(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  double m = 0.0, ss = 0.0;
  for (double x : v) m += x / v.size();
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / (v.size() - 1));
}

bool has_scheme(const json& scheme) { return scheme.is_object() && scheme.contains("provenance"); }

// Every threshold group and every rate point against the scheme. A threshold is within when
// |scheme/DEM - 1| <= max(bed-to-bed scatter / mean, 10%); a rate point within k sigma when
// |scheme - DEM| <= k Poisson sigma, and, counting the point's between-bed scatter as well,
// within 3 sqrt(Poisson^2 + v DEM^2) (rate_point_scatter). The scheme's rate uses the scheme's
// own threshold, as a host would.
SchemeComparison compare_scheme(const ReportData& r, const json& scheme, const std::string& label) {
  SchemeComparison out;
  out.label = label;
  const LoadedScheme ls(scheme);
  for (const auto& [k, gr] : r.groups) {
    const auto& [mat, d, coh] = k;
    if (gr.ut.empty()) continue;
    SchemePoint p{"threshold", mat, d, coh, NAN, gr.ut.size()};
    for (double v : gr.ut) p.dem = (std::isnan(p.dem) ? 0.0 : p.dem) + v / gr.ut.size();
    p.scatter = sample_std(gr.ut);
    p.scheme = ls.threshold(ls.material(mat), d, coh);
    const double tol = std::max(std::isfinite(p.scatter) ? p.scatter / p.dem : 0.0, 0.10);
    p.within = std::fabs(p.scheme / p.dem - 1.0) <= tol;
    for (SchemeTally* t : {static_cast<SchemeTally*>(&out), &out.by_material[mat]}) {
      ++t->thresholds;
      t->thresholds_within += p.within;
    }
    out.points.push_back(p);
  }
  const std::map<RatePointKey, RatePointScatter> beds = rate_point_scatter(r);
  for (const auto& res : r.results)
    for (const auto& q : res.rates) {
      const int m = ls.material(res.material);
      SchemePoint p{"rate", res.material, res.diameter_m, res.cohesion_G, q.u_star_m_s, 1};
      p.dem = q.rate_per_m2_s;
      p.scatter = q.rate_sigma_per_m2_s;
      p.scheme = ls.rate(m, res.diameter_m, q.u_star_m_s, ls.threshold(m, res.diameter_m, res.cohesion_G));
      p.steady = q.steady;
      const double dev = std::fabs(p.scheme - p.dem);
      p.within = dev <= 3.0 * p.scatter;
      const auto it = beds.find({res.material, res.diameter_m, res.cohesion_G});
      const double v = it == beds.end() ? 0.0 : it->second.excess_relative_variance;
      p.scatter_with_beds = std::sqrt(p.scatter * p.scatter + v * p.dem * p.dem);
      p.within_with_beds = dev <= 3.0 * p.scatter_with_beds;
      if (p.steady)
        for (SchemeTally* t : {static_cast<SchemeTally*>(&out), &out.by_material[res.material]}) {
          ++t->rates;
          t->rates_within3 += p.within;
          t->rates_within2 += dev <= 2.0 * p.scatter;
          t->rates_within3_with_beds += p.within_with_beds;
        }
      out.points.push_back(p);
    }
  return out;
}

double RateCeilingTally::median_abs_z() const { return quantile(abs_z, 0.5); }

namespace {

// The steady rates of each (material, d, F_phi) that carry a Poisson sigma.
std::map<RatePointKey, std::vector<const RateRecord*>> steady_rates_by_point(const ReportData& r) {
  std::map<RatePointKey, std::vector<const RateRecord*>> by_point;
  for (const auto& res : r.results)
    for (const auto& q : res.rates)
      if (q.steady && q.rate_sigma_per_m2_s > 0.0) by_point[{res.material, res.diameter_m, res.cohesion_G}].push_back(&q);
  return by_point;
}

}  // namespace

std::map<RatePointKey, RatePointScatter> rate_point_scatter(const ReportData& r) {
  std::map<RatePointKey, RatePointScatter> out;
  for (const auto& [key, rates] : steady_rates_by_point(r)) {
    RatePointScatter& s = out[key];
    s.rates = rates.size();
    std::vector<fit::PoissonCount> counts;
    std::vector<double> ln_u;
    for (const auto* q : rates) {
      counts.push_back(fit::poisson_count(q->rate_per_m2_s, q->rate_sigma_per_m2_s));
      ln_u.push_back(std::log(q->u_star_m_s));
    }
    try {
      s.law = fit::fit_poisson_line(counts, ln_u);
    } catch (const std::exception&) {
      continue;
    }
    s.fitted = true;
    if (rates.size() <= 2) continue;
    double sum_r2 = 0.0, sum_s2 = 0.0;
    for (std::size_t i = 0; i < rates.size(); ++i) {
      const double f = std::exp(s.law.a + s.law.b * ln_u[i]);
      const double rel = (rates[i]->rate_per_m2_s - f) / f, sig = rates[i]->rate_sigma_per_m2_s / f;
      sum_r2 += rel * rel;
      sum_s2 += sig * sig;
    }
    const double n = static_cast<double>(rates.size());
    s.excess_relative_variance = std::max(0.0, (n / (n - 2.0) * sum_r2 - sum_s2) / n);
  }
  return out;
}

RateCeiling rate_ceiling(const ReportData& r) {
  const auto by_point = steady_rates_by_point(r);
  const auto scatter = rate_point_scatter(r);
  RateCeiling out;
  for (const auto& [key, rates] : by_point) {
    RateCeilingTally* tallies[] = {&out, &out.by_material[std::get<0>(key)]};
    const RatePointScatter& s = scatter.at(key);
    if (!s.fitted) {
      for (RateCeilingTally* t : tallies) ++t->groups_undetermined;
      continue;
    }
    for (RateCeilingTally* t : tallies) ++t->groups;
    for (const RateRecord* q : rates) {
      const double z = (std::exp(s.law.a + s.law.b * std::log(q->u_star_m_s)) - q->rate_per_m2_s) / q->rate_sigma_per_m2_s;
      for (RateCeilingTally* t : tallies) {
        ++t->rates;
        t->rates_within3 += std::fabs(z) <= 3.0;
        t->abs_z.push_back(std::fabs(z));
      }
    }
  }
  return out;
}

std::string percent(double x) { return std::isfinite(x) ? g(100.0 * x, 3) + "%" : "n/a"; }

void write_scheme_vs_dem_csv(Writer& w, const std::vector<SchemeComparison>& cs) {
  std::vector<std::string> rows;
  for (const auto& c : cs)
    for (const auto& p : c.points)
      rows.push_back(c.label + "," + p.quantity + "," + p.material + "," + g(p.d * 1e6, 6) + "," + g(p.cohesion_G, 6) + "," +
                     g(p.u_star, 6) + "," + std::to_string(p.beds) + "," + g(p.dem, 8) + "," + g(p.scatter, 8) + "," +
                     g(p.scheme, 8) + "," + g(p.scheme / p.dem - 1.0, 6) + "," + (p.steady ? "1" : "0") + "," +
                     (p.within ? "1" : "0") + "," + g(p.scatter_with_beds, 8) + "," +
                     (p.quantity == "rate" ? (p.within_with_beds ? "1" : "0") : ""));
  w.csv("fig_scheme_vs_dem.csv",
        "scheme,quantity,material,diameter_um,cohesion_G,u_star_m_s,beds,dem,dem_scatter,scheme_value,relative_error,steady,"
        "within,dem_sigma_with_beds,within_with_beds",
        rows);
}

// Two panels, thresholds and rates: the scheme's prediction against the DEM's measurement with
// its scatter, one point style per scheme and material, and the 1:1 line.
void plot_scheme_vs_dem(Writer& w, const std::vector<SchemeComparison>& cs) {
  const std::string f = quote("fig_scheme_vs_dem.csv");
  std::string p = "set multiplot layout 1,2 title 'Scheme vs DEM (error bars: bed-to-bed scatter, Poisson sigma)'\n";
  const char* panels[][3] = {{"threshold", "u*_t DEM (m/s)", "u*_t scheme (m/s)"},
                             {"rate", "N_e DEM (m^{-2} s^{-1})", "N_e scheme (m^{-2} s^{-1})"}};
  for (const auto& pn : panels) {
    // Logarithmic axes for both: a Table 2 campaign's thresholds span 0.1-20 m/s, its rates 1e5-1e10.
    p += std::string("set logscale xy\n") + "set xlabel '" + pn[1] + "'\nset ylabel '" + pn[2] +
         "'\nset key inside top left\nplot x with lines lc rgb 'gray' title '1:1'";
    int pt = 7;
    for (const auto& c : cs)
      for (const auto& m : c.by_material) {
        p += ", " + f + " skip 1 using (strcol(1) eq '" + c.label + "' && strcol(2) eq '" + pn[0] +
             "' && strcol(3) eq '" + m.first + "' ? $8 : NaN):10:9 with xerrorbars pt " + std::to_string(pt) +
             " title '" + c.label + ", " + m.first + "'";
        pt += 2;
      }
    p += "\n";
  }
  w.plot("fig_scheme_vs_dem", p + "unset multiplot");
}

void summary_scheme_vs_dem(std::ostringstream& md, const RateCeiling& ceiling, const std::vector<SchemeComparison>& cs) {
  if (cs.empty()) return;  // no scheme to compare
  md << "## Scheme vs DEM\n\n"
        "Every campaign point against the scheme through libentrain: thresholds as the bed mean with the bed-to-bed "
        "standard deviation, rates per bed with their Poisson sigma, the scheme's rate at the scheme's own threshold "
        "(as a host uses it). A rate also counts against sqrt(Poisson^2 + v N^2), v its (material, d, F_phi)'s "
        "relative between-bed variance beyond counting statistics about that point's own power of u* (the rate "
        "ceiling below; column `dem_sigma_with_beds`). Figure `fig_scheme_vs_dem.png`, data `fig_scheme_vs_dem.csv`.\n\n";
  md << "The rate ceiling: a power of u* fitted at each (material, d, F_phi) to its own steady rates alone ("
     << ceiling.groups << " of them, " << 2 * ceiling.groups << " parameters) puts " << ceiling.rates_within3 << " of "
     << ceiling.rates << " steady rates within 3 Poisson sigma ("
     << percent(ceiling.rates ? double(ceiling.rates_within3) / ceiling.rates : NAN) << ")";
  if (ceiling.groups_undetermined)
    md << "; " << ceiling.groups_undetermined << " (material, d, F_phi) have too few rates to fit a power";
  md << ". The rates it misses scatter between beds at equal u* beyond their counting statistics, or follow no "
        "power of u*: no rate law that is a power of u* at each (material, d, F_phi) comes closer. Their "
        "distance from those powers in Poisson sigmas measures that scatter: counting statistics alone give a "
        "median |z| of 0.674.\n\n"
        "| material | points fitted | steady rates | within 3 sigma of their own power | median abs z |\n"
        "|---|---|---|---|---|\n";
  for (const auto& [mat, t] : ceiling.by_material)
    md << "| " << mat << " | " << t.groups << " | " << t.rates << " | " << t.rates_within3 << " ("
       << percent(t.rates ? double(t.rates_within3) / t.rates : NAN) << ") | " << g(t.median_abs_z(), 3) << " |\n";
  md << "\n";
  auto tally_line = [](std::ostringstream& o, const SchemeTally& t) {
    o << "thresholds within max(scatter, 10%): " << t.thresholds_within << " of " << t.thresholds
      << "; steady rate points within 3 Poisson sigma: " << t.rates_within3 << " of " << t.rates << " ("
      << percent(t.rates ? double(t.rates_within3) / t.rates : NAN) << "; within 2 sigma: " << t.rates_within2
      << "); within 3 sqrt(Poisson^2 + between-bed variance): " << t.rates_within3_with_beds << " ("
      << percent(t.rates ? double(t.rates_within3_with_beds) / t.rates : NAN) << ")";
  };
  for (const auto& c : cs) {
    md << "### " << c.label << "\n\nAll materials: ";
    tally_line(md, c);
    md << ".\n\n";
    for (const auto& [mat, t] : c.by_material) {
      md << "- " << mat << ": ";
      tally_line(md, t);
      md << "\n";
    }
    md << "\n";
    md << "| quantity | material | d (um) | F_phi (G) | u* (m/s) | DEM | scatter / sigma | scheme | error | within |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : c.points)
      md << "| " << p.quantity << (p.steady ? "" : " (not steady)") << " | " << p.material << " | " << g(p.d * 1e6) << " | "
         << g(p.cohesion_G) << " | " << g(p.u_star) << " | " << g(p.dem) << " | " << g(p.scatter, 3) << " | " << g(p.scheme)
         << " | " << percent(p.scheme / p.dem - 1.0) << " | " << (p.within ? "yes" : "no") << " |\n";
    md << "\n";
  }
}

std::string law_name(fit::Law l) {
  switch (l) {
    case fit::Law::threshold: return "threshold";
    case fit::Law::rate: return "rate";
    case fit::Law::takeoff_speed: return "take-off speed";
    case fit::Law::takeoff_angle_alpha: return "alpha";
  }
  return "";
}

std::string with_ci(const fit::Estimate& e) {
  if (!std::isfinite(e.value)) return "not determined";
  return std::isfinite(e.ci.lo) ? g(e.value) + " [" + g(e.ci.lo) + ", " + g(e.ci.hi) + "]" : g(e.value);
}

// The power table's nodes: where each sits (d, F_phi, T = u*t / sqrt(g d) of the selected
// threshold law), its rate at the threshold and its power of u*/u*t, with their intervals.
void summary_rate_table(std::ostringstream& md, const fit::FormCandidate& c) {
  md << "power-table nodes:\n\n| d (um) | F_phi (G) | u*t / sqrt(g d) | N_t (m^-2 s^-1) [95%] | power of u*/u*t [95%] |\n"
        "|---|---|---|---|---|\n";
  for (std::size_t i = 0, n = c.table_nodes(); i < n; ++i) {
    const std::string at = "nodes/" + std::to_string(i) + "/";
    const fit::Estimate* d = c.parameter(at + "d_m");
    md << "| " << g(d->value * 1e6) << " | " << g(c.parameter(at + "cohesion_G")->value) << " | "
       << g(c.parameter(at + "threshold_over_sqrt_gd")->value) << " | "
       << with_ci(*c.parameter(at + "rate_at_threshold_per_m2_s")) << " | "
       << with_ci(*c.parameter(at + "exponent")) << " |\n";
  }
  md << "\n";
}

// The threshold table's nodes: where each sits and its threshold, with its interval.
void summary_threshold_table(std::ostringstream& md, const fit::FormCandidate& c) {
  md << "threshold-table nodes:\n\n| d (um) | F_phi (G) | u*t (m/s) [95%] |\n|---|---|---|\n";
  for (std::size_t i = 0, n = c.table_nodes(); i < n; ++i) {
    const std::string at = "nodes/" + std::to_string(i) + "/";
    const fit::Estimate* d = c.parameter(at + "d_m");
    md << "| " << g(d->value * 1e6) << " | " << g(c.parameter(at + "cohesion_G")->value) << " | "
       << with_ci(*c.parameter(at + "u_star_t_m_s")) << " |\n";
  }
  md << "\n";
}

void summary_form_comparison(std::ostringstream& md, const fit::SchemeFit& sf) {
  const fit::SelectionRule rule;  // the rule select_forms applies
  md << "## Form comparison\n\n"
        "Each candidate fitted by maximum likelihood to the campaign; held-out error leaving one physical bed out "
        "(and one cohesion level or diameter out where the campaign has more than two); AIC and BIC from the fit's "
        "likelihood; for rates QAIC/QBIC, the likelihood divided by the over-dispersion phi (Pearson chi^2 / (n - k) of "
        "the largest candidate, >= 1). A candidate replaces the seed's form when the campaign has at least "
     << rule.min_physical_beds << " beds, its AIC is at least " << g(rule.min_aic_gain)
     << " below the seed form's and its held-out error is no larger in every split; a table (threshold-table, "
        "power-table) then replaces the law so selected only where that law lacks fit against it (likelihood-ratio "
        "test at p = "
     << g(rule.table_lack_of_fit_p) << "; docs/calibration.md).\n\n";
  for (const auto& m : sf.materials)
    for (const auto& ls : m.forms.laws) {
      md << "### " << m.material << ": " << law_name(ls.law) << "\n\nHeld-out measure: " << ls.heldout_measure << ". "
         << ls.reason << ".\n\n| form | parameters | k | n | ln L | AIC | BIC | phi | held-out bed | cohesion | diameter | KS p | |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (std::size_t j = 0; j < ls.candidates.size(); ++j) {
        const fit::FormCandidate& c = ls.candidates[j];
        std::string ps;
        if (c.form == "power-table")
          ps = std::to_string(c.k / 2) + " nodes (below)";
        else if (c.form == "threshold-table")
          ps = std::to_string(c.k - 1) + " nodes (below)";
        else
          for (const auto& p : c.params) ps += (ps.empty() ? "" : ", ") + p.name + " = " + g(p.estimate.value);
        md << "| " << c.form << " | " << (c.identifiable ? ps : "not determined") << " | " << c.k << " | " << c.n << " | "
           << g(c.log_likelihood, 6) << " | " << g(c.aic, 6) << " | " << g(c.bic, 6) << " | " << g(c.dispersion, 3) << " | "
           << g(c.heldout_bed) << " | "
           << g(c.heldout_cohesion) << " | " << g(c.heldout_diameter) << " | " << (c.ks_p >= 0 ? g(c.ks_p, 3) : "-") << " | "
           << (j == ls.selected ? "selected" : "") << " |\n";
      }
      md << "\n";
      for (const fit::FormCandidate& c : ls.candidates)
        if (c.form == "power-table" && c.identifiable) summary_rate_table(md, c);
        else if (c.form == "threshold-table" && c.identifiable) summary_threshold_table(md, c);
    }
}

void summary_domain(std::ostringstream& md, const json& scheme) {
  if (!has_scheme(scheme)) return;
  md << "## Calibrated domain\n\nWhere the written scheme holds, as it states it (`materials/<name>/domain`, "
        "docs/scheme-format.md): the diameters and cohesions of the beds with a threshold, and the rate runs above "
        "their bed's threshold. Beyond it the laws extrapolate, unless a host chooses the clamp or refuse domain "
        "policy (docs/runtime.md, \"Calibrated domain\").\n\n"
        "| material | d | F_phi | u*/u*t | u* |\n|---|---|---|---|---|\n";
  for (const DomainText& t : scheme_domain_text(scheme.dump())) {
    if (!t.known) {
      md << "| " << t.material << " | unknown | | | |\n";
      continue;
    }
    md << "| " << t.material << " | " << t.diameters << " | " << t.cohesions << " | " << t.u_star_over_threshold << " | "
       << t.u_star << " |\n";
  }
  md << "\n";
}

// The seed-forms scheme and, when the written one differs, the written one.
std::vector<SchemeComparison> scheme_comparisons(const ReportData& r, const json& scheme) {
  if (!has_scheme(scheme)) return {};  // results that determine no scheme (a threshold study)
  SchemeWriteInfo info;
  info.producer = scheme["provenance"].value("producer", "");
  info.date_utc = scheme["provenance"].value("date", "");
  std::vector<SchemeComparison> out;
  bool same_as_seed = false;
  try {
    const json seed = scheme_json(r.sf, r.c, r.results, info, SchemeForms::seed);
    out.push_back(compare_scheme(r, seed, "seed forms"));
    same_as_seed = seed["materials"] == scheme["materials"];
  } catch (const std::runtime_error&) {
    // the results do not determine the seed forms: only the written scheme is compared
  }
  if (!same_as_seed) out.push_back(compare_scheme(r, scheme, "written scheme"));
  return out;
}

}  // namespace entrain::cal::report_parts
