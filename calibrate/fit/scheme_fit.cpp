#include "calibrate/fit/scheme_fit.hpp"

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>

#include "calibrate/fit/form_select.hpp"
#include "common/constants.hpp"
#include "common/hash.hpp"

namespace entrain::cal::fit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Point estimates of one fit; NaN where the data do not determine a value.
struct Point {
  double A_N = kNaN, xi = kNaN;
  double med_a = kNaN, med_b = kNaN, mean_a = kNaN, mean_b = kNaN;
  double sigma_ln = kNaN, cv = kNaN;
  double alpha_med = kNaN, alpha_sig = kNaN, beta_mean = kNaN, beta_std = kNaN;
};

struct Detail {
  std::size_t an_beds = 0, xi_points = 0, xi_beds = 0;
  std::size_t speed_samples = 0, alpha_samples = 0, beta_samples = 0, beds_with_takeoffs = 0;
  std::size_t alpha_excluded = 0, beds_without_threshold = 0;
  double speed_ks_p = -1.0, alpha_ks_p = -1.0, beta_ks_p = -1.0;
  std::vector<SpeedGroup> groups;
};

// Eq. 12: u*t = A_N x, fitted with weights 1/x^2, i.e. the mean of u*t/x, so that the large
// cohesions (large u*t) do not outweigh the cohesionless beds.
void fit_threshold(const std::vector<const BedRecord*>& beds, const FitOptions& o, Point& p, Detail* detail) {
  std::vector<double> x, y, w;
  std::size_t missing = 0;
  for (const BedRecord* b : beds) {
    if (!b->threshold_found) {
      ++missing;
      continue;
    }
    const double r = shao_lu_regressor(b->diameter_m, b->density_kg_m3, b->cohesion_G,
                                       o.rho_f_kg_m3, o.g_m_s2);
    x.push_back(r);
    y.push_back(b->u_star_t_m_s);
    w.push_back(1.0 / (r * r));
  }
  if (!x.empty()) p.A_N = fit_through_origin(x, y, w);
  if (detail) {
    detail->an_beds = x.size();
    detail->beds_without_threshold = missing;
  }
}

// Eq. 13: N_e d^3 = xi u* (1 - u*t^2/u*^2), with each bed's own measured threshold; scaling
// by d^3 puts all diameters on one footing.
void fit_rate(const std::vector<const BedRecord*>& beds, Point& p, Detail* detail) {
  std::vector<double> x, y;
  std::size_t nbeds = 0;
  for (const BedRecord* b : beds) {
    if (!b->threshold_found) continue;
    bool used = false;
    for (const RatePoint& r : b->rates) {
      if (!(r.u_star_m_s > b->u_star_t_m_s)) continue;
      const double ratio = b->u_star_t_m_s / r.u_star_m_s;
      x.push_back(r.u_star_m_s * (1.0 - ratio * ratio));
      y.push_back(r.rate_per_m2_s * std::pow(b->diameter_m, 3));
      used = true;
    }
    nbeds += used ? 1 : 0;
  }
  if (!x.empty()) p.xi = fit_through_origin(x, y);
  if (detail) {
    detail->xi_points = x.size();
    detail->xi_beds = nbeds;
  }
}

// The take-offs of the beds: speeds per (d, cohesion, u* level) group, and all angles.
struct TakeoffSample {
  struct Group {
    std::vector<double> v;
    double u_sum = 0.0;
  };
  std::map<std::tuple<double, double, std::size_t>, Group> groups;
  std::vector<double> alpha, beta;
  std::size_t alpha_excluded = 0, beds_with = 0;
};

TakeoffSample collect_takeoffs(const std::vector<const BedRecord*>& beds) {
  TakeoffSample s;
  for (const BedRecord* b : beds) {
    bool any = false;
    for (std::size_t j = 0; j < b->rates.size(); ++j) {
      const RatePoint& r = b->rates[j];
      if (r.takeoffs.empty()) continue;
      any = true;
      TakeoffSample::Group& a = s.groups[{b->diameter_m, b->cohesion_G, j}];
      for (const Takeoff& t : r.takeoffs) {
        if (t.speed_m_s > 0.0) {
          a.v.push_back(t.speed_m_s);
          a.u_sum += r.u_star_m_s;
        }
        if (t.alpha_rad > 0.0)
          s.alpha.push_back(t.alpha_rad);
        else
          ++s.alpha_excluded;
        s.beta.push_back(t.beta_rad);
      }
    }
    s.beds_with += any ? 1 : 0;
  }
  return s;
}

// Take-off speed: lognormal per group, then lines through the groups' medians and means, and
// the spread about the median line. Returns the standardised log-speeds (for the KS test).
std::vector<double> fit_speed(const std::vector<const BedRecord*>& beds, const TakeoffSample& s,
                              const FitOptions& o, Point& p, Detail* detail) {
  std::vector<double> gu, gmed, gmean, gstd, gn;
  double ss_ln = 0.0;
  std::size_t n_ln = 0;
  for (const auto& [key, a] : s.groups) {
    if (a.v.size() < o.min_group_takeoffs) continue;
    const LognormalFit f = fit_lognormal(a.v, detail != nullptr);
    const double u = a.u_sum / static_cast<double>(a.v.size());
    gu.push_back(u);
    gmed.push_back(f.median);
    gmean.push_back(f.mean);
    gstd.push_back(f.std);
    gn.push_back(static_cast<double>(f.n));
    ss_ln += f.sigma_ln * f.sigma_ln * static_cast<double>(f.n);
    n_ln += f.n;
    if (detail)
      detail->groups.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), u, f});
  }
  const auto [umin, umax] = std::minmax_element(gu.begin(), gu.end());
  if (gu.size() >= 2 && *umax > *umin) {
    // Weights n: the variance of a group's median scales as 1/n.
    const LineFit lm = fit_line(gu, gmed, gn);
    const LineFit la = fit_line(gu, gmean, gn);
    p.med_a = lm.a;
    p.med_b = lm.b;
    p.mean_a = la.a;
    p.mean_b = la.b;
    p.cv = fit_through_origin(gmean, gstd, gn);
  }
  // Spread: the log-width about the fitted median line, each take-off at its own u*, so that
  // pooling beds whose u* differ (u* relative to each bed's threshold) does not widen it.
  std::vector<double> z;
  if (std::isfinite(p.med_a)) {
    for (const BedRecord* b : beds)
      for (const RatePoint& r : b->rates) {
        const double med = p.med_a + p.med_b * r.u_star_m_s;
        if (!(med > 0.0)) continue;
        for (const Takeoff& t : r.takeoffs)
          if (t.speed_m_s > 0.0) z.push_back(std::log(t.speed_m_s) - std::log(med));
      }
    double ss = 0.0;
    for (double v : z) ss += v * v;
    if (!z.empty()) p.sigma_ln = std::sqrt(ss / static_cast<double>(z.size()));
  } else if (n_ln > 0) {
    p.sigma_ln = std::sqrt(ss_ln / static_cast<double>(n_ln));
  }
  return z;
}

// Take-off angles: alpha lognormal, beta normal (Sec. 3.3).
void fit_angles(const TakeoffSample& s, Point& p, Detail* detail) {
  if (s.alpha.size() >= 2) {
    const LognormalFit fa = fit_lognormal(s.alpha, detail != nullptr);
    p.alpha_med = fa.median;
    p.alpha_sig = fa.sigma_ln;
    if (detail) detail->alpha_ks_p = fa.ks.p_value;
  }
  if (s.beta.size() >= 2) {
    const NormalFit fb = fit_normal(s.beta, detail != nullptr);
    p.beta_mean = fb.mean;
    p.beta_std = fb.std;
    if (detail) detail->beta_ks_p = fb.ks.p_value;
  }
}

void fill_takeoff_detail(const TakeoffSample& s, std::vector<double> z, const Point& p, Detail& detail) {
  std::size_t ns = 0;
  for (const auto& [key, a] : s.groups) ns += a.v.size();
  detail.speed_samples = ns;
  detail.alpha_samples = s.alpha.size();
  detail.beta_samples = s.beta.size();
  detail.alpha_excluded = s.alpha_excluded;
  detail.beds_with_takeoffs = s.beds_with;
  // Goodness of the whole speed rule: standardised log-speeds against N(0, 1).
  if (!z.empty() && p.sigma_ln > 0.0) {
    for (double& v : z) v /= p.sigma_ln;
    detail.speed_ks_p = ks_test(z, [](double v) { return normal_cdf(v, 0.0, 1.0); }).p_value;
  }
}

Point fit_point(const std::vector<const BedRecord*>& beds, const FitOptions& o, Detail* detail) {
  Point p;
  fit_threshold(beds, o, p, detail);
  fit_rate(beds, p, detail);
  const TakeoffSample s = collect_takeoffs(beds);
  std::vector<double> z = fit_speed(beds, s, o, p, detail);
  fit_angles(s, p, detail);
  if (detail) fill_takeoff_detail(s, std::move(z), p, *detail);
  return p;
}

void validate(const BedRecord& b, std::size_t i) {
  auto bad = [&](const std::string& field, const std::string& range) {
    throw std::invalid_argument("bed record " + std::to_string(i) + " (" + b.material + "): " +
                                field + " must be " + range);
  };
  if (b.material.empty()) bad("material", "a non-empty name");
  if (!(b.diameter_m > 0.0 && std::isfinite(b.diameter_m))) bad("diameter_m", "finite and > 0");
  if (!(b.density_kg_m3 > 0.0 && std::isfinite(b.density_kg_m3))) bad("density_kg_m3", "finite and > 0");
  if (!(b.cohesion_G >= 0.0 && std::isfinite(b.cohesion_G))) bad("cohesion_G", "finite and >= 0");
  if (b.threshold_found && !(b.u_star_t_m_s > 0.0 && std::isfinite(b.u_star_t_m_s)))
    bad("u_star_t_m_s", "finite and > 0 when threshold_found");
  for (const RatePoint& r : b.rates) {
    if (!(r.u_star_m_s > 0.0 && std::isfinite(r.u_star_m_s))) bad("rates[].u_star_m_s", "finite and > 0");
    if (!(r.rate_per_m2_s >= 0.0 && std::isfinite(r.rate_per_m2_s))) bad("rates[].rate_per_m2_s", "finite and >= 0");
    for (const Takeoff& t : r.takeoffs)
      if (!std::isfinite(t.speed_m_s) || !std::isfinite(t.alpha_rad) || !std::isfinite(t.beta_rad))
        bad("rates[].takeoffs[]", "finite (speed, alpha, beta)");
  }
}

Estimate make(double value, const std::vector<double>& boot, double level, std::size_t clusters,
              std::size_t samples, std::size_t beds, double ks_p = -1.0) {
  Estimate e;
  e.value = value;
  e.samples = samples;
  e.beds = beds;
  e.ks_p = ks_p;
  std::vector<double> finite;
  for (double v : boot)
    if (std::isfinite(v)) finite.push_back(v);
  // Fewer than half the replicates usable: the interval would describe a selected subset.
  if (std::isfinite(value) && finite.size() * 2 >= boot.size() && !finite.empty())
    e.ci = percentile_interval(finite, expanded_level(level, clusters));
  else
    e.ci = {kNaN, kNaN};
  return e;
}

}  // namespace

double shao_lu_regressor(double diameter_m, double density_kg_m3, double cohesion_G,
                         double rho_f_kg_m3, double g_m_s2) {
  const double d = diameter_m;
  // Grain mass m = pi d^3 rho_p / 6, multiplied in this order. common::sphere_mass_kg
  // (rho pi d^3 / 6) rounds differently: the regressor then moves in its last bit for 10 of the
  // 24 (material, d, cohesion) of campaigns/jia-wang-table2.json, and with it the fitted A_N.
  const double m = common::kPi * d * d * d * density_kg_m3 / 6.0;
  const double gamma = cohesion_G * m * g_m_s2 / d;  // gamma = F_Phi / d
  return std::sqrt((density_kg_m3 - rho_f_kg_m3) / rho_f_kg_m3 * g_m_s2 * d + gamma / (rho_f_kg_m3 * d));
}

namespace {

// Refits of o.bootstrap_replicates resamples of whole physical beds (records sharing a bed_key, in
// sorted order); a degenerate refit is a Point of NaNs and counts in `failed`. Sets
// `units_out` to the number of physical beds.
std::vector<Point> bootstrap(const std::vector<const BedRecord*>& beds, const FitOptions& o, gsl_rng* rng,
                             std::size_t& units_out, int& failed) {
  std::map<std::string, std::vector<const BedRecord*>> by_bed;
  for (std::size_t i = 0; i < beds.size(); ++i)
    by_bed[beds[i]->bed_key.empty() ? "#" + std::to_string(i) : beds[i]->bed_key].push_back(beds[i]);
  std::vector<const std::vector<const BedRecord*>*> units;
  for (const auto& [key, recs] : by_bed) units.push_back(&recs);
  units_out = units.size();
  std::vector<Point> boot;
  std::vector<const BedRecord*> pick;
  for (int r = 0; r < o.bootstrap_replicates; ++r) {
    pick.clear();
    for (std::size_t k = 0; k < units.size(); ++k) {
      const auto* u = units[gsl_rng_uniform_int(rng, units.size())];
      pick.insert(pick.end(), u->begin(), u->end());
    }
    try {
      boot.push_back(fit_point(pick, o, nullptr));
    } catch (const std::invalid_argument&) {
      ++failed;  // e.g. a replicate holding a single u* level
      boot.push_back(Point{});
    }
  }
  return boot;
}

// One material's estimates: the point fit, with its intervals (at level L) from the bootstrap
// replicates over `nu` physical beds.
MaterialFit material_fit(const std::string& name, const std::vector<const BedRecord*>& beds, const Point& p,
                         const Detail& d, const std::vector<Point>& boot, std::size_t nu, double L) {
  auto col = [&](double Point::*f) {
    std::vector<double> v;
    v.reserve(boot.size());
    for (const Point& q : boot) v.push_back(q.*f);
    return v;
  };
  MaterialFit m;
  m.material = name;
  m.density_kg_m3 = beds.front()->density_kg_m3;
  m.beds = beds.size();
  m.beds_without_threshold = d.beds_without_threshold;
  m.alpha_excluded = d.alpha_excluded;
  m.speed_groups = d.groups;
  const std::size_t ng = d.groups.size();
  m.physical_beds = nu;
  m.A_N = make(p.A_N, col(&Point::A_N), L, nu, d.an_beds, d.an_beds);
  m.xi = make(p.xi, col(&Point::xi), L, nu, d.xi_points, d.xi_beds);
  m.speed_median_a = make(p.med_a, col(&Point::med_a), L, nu, d.speed_samples, d.beds_with_takeoffs);
  m.speed_median_b = make(p.med_b, col(&Point::med_b), L, nu, d.speed_samples, d.beds_with_takeoffs);
  m.speed_mean_a = make(p.mean_a, col(&Point::mean_a), L, nu, d.speed_samples, d.beds_with_takeoffs);
  m.speed_mean_b = make(p.mean_b, col(&Point::mean_b), L, nu, d.speed_samples, d.beds_with_takeoffs);
  m.speed_sigma_ln = make(p.sigma_ln, col(&Point::sigma_ln), L, nu, d.speed_samples, d.beds_with_takeoffs, d.speed_ks_p);
  m.speed_cv = make(p.cv, col(&Point::cv), L, nu, ng, d.beds_with_takeoffs);
  m.alpha_median_rad = make(p.alpha_med, col(&Point::alpha_med), L, nu, d.alpha_samples, d.beds_with_takeoffs, d.alpha_ks_p);
  m.alpha_sigma_ln = make(p.alpha_sig, col(&Point::alpha_sig), L, nu, d.alpha_samples, d.beds_with_takeoffs, d.alpha_ks_p);
  m.beta_mean_rad = make(p.beta_mean, col(&Point::beta_mean), L, nu, d.beta_samples, d.beds_with_takeoffs, d.beta_ks_p);
  m.beta_std_rad = make(p.beta_std, col(&Point::beta_std), L, nu, d.beta_samples, d.beds_with_takeoffs, d.beta_ks_p);
  return m;
}

}  // namespace

SchemeFit fit_scheme(const std::vector<BedRecord>& beds_in, const FitOptions& o) {
  if (beds_in.empty()) throw std::invalid_argument("fit_scheme: no bed records");
  if (o.bootstrap_replicates < 0 || o.bootstrap_replicates > 1000000)
    throw std::invalid_argument("fit_scheme: bootstrap_replicates must be in [0, 1000000]");
  if (!(o.level > 0.0 && o.level < 1.0)) throw std::invalid_argument("fit_scheme: level must be in (0, 1)");
  for (std::size_t i = 0; i < beds_in.size(); ++i) validate(beds_in[i], i);

  // Order-free: the same records in any order (threads, ranks, shards) give the same fit.
  std::vector<const BedRecord*> sorted;
  for (const BedRecord& b : beds_in) sorted.push_back(&b);
  std::sort(sorted.begin(), sorted.end(), [](const BedRecord* a, const BedRecord* b) {
    return std::tie(a->material, a->diameter_m, a->cohesion_G, a->repeat) <
           std::tie(b->material, b->diameter_m, b->cohesion_G, b->repeat);
  });
  std::map<std::string, std::vector<const BedRecord*>> by_material;
  for (const BedRecord* b : sorted) by_material[b->material].push_back(b);

  SchemeFit out;
  out.options = o;
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  if (!rng) throw std::runtime_error("fit_scheme: cannot allocate the random generator");
  for (const auto& [name, beds] : by_material) {
    Detail d;
    const Point p = fit_point(beds, o, &d);
    gsl_rng_set(rng.get(), static_cast<unsigned long>((o.bootstrap_seed ^ common::fnv1a64(name)) & 0xffffffffull));
    std::size_t units = 0;
    const std::vector<Point> boot = bootstrap(beds, o, rng.get(), units, out.bootstrap_failed);
    out.materials.push_back(material_fit(name, beds, p, d, boot, units, o.level));
    if (o.select_forms) out.materials.back().forms = select_forms(beds, o);
  }
  return out;
}

}  // namespace entrain::cal::fit
