#include "calibrate/fit/form_select.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_rng.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include "calibrate/fit/stats.hpp"
#include "common/constants.hpp"
#include "common/hash.hpp"
#include "common/range.hpp"
#include "common/rate_table.hpp"
#include "common/threshold_law.hpp"
#include "common/threshold_table.hpp"

namespace entrain::cal::fit {

double threshold_diameter_powers(double A_N, double c_phi, double n_phi, double p_d, double p_d0, double d,
                                 double rho_p, double cohesion_G, double rho_f, double g) {
  return common::threshold_eq12_powers_m_s(A_N, c_phi, n_phi, p_d, p_d0, d, rho_p, cohesion_G, rho_f, g);
}

double rate_ratio_power(double xi, double m, double u, double ut, double d) {
  if (!(u > ut)) return 0.0;
  return xi * ((u - ut) * (u + ut) / u) * std::pow(u / ut, m) / (d * d * d);
}

double rate_threshold_power(double xi, double m, double q, double u, double ut, double d, double g) {
  return rate_ratio_power(xi, m, u, ut, d) * std::pow(ut / std::sqrt(g * d), q);
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The scheme format's range of the rate exponents m and q (src/scheme_ranges.hpp): a fit never
// writes a value the loader refuses.
constexpr double kExponentLo = -5.0, kExponentHi = 10.0;
constexpr double kLn2Pi = 1.8378770664093453;  // ln(2 pi)
using Beds = std::vector<const BedRecord*>;
using Params = std::vector<double>;

struct Score {
  double sum = 0.0;
  std::size_t n = 0;
  Score& operator+=(const Score& o) {
    sum += o.sum;
    n += o.n;
    return *this;
  }
};

// One candidate form: its fit, the log-likelihood the fit maximises, and the held-out loss.
struct Model {
  std::string form;
  std::vector<std::string> names;        // parameter names, as the scheme format has them
  std::function<int(const Beds&)> k;     // likelihood parameters for these data
  std::function<bool(const Beds&)> identifiable;
  std::function<Params(const Beds&)> fit;
  std::function<Score(const Params&, const Beds&)> loglik;
  std::function<Score(const Params&, const Beds&)> loss;  // held-out loss (sum, count)
  std::function<double(const Params&, const Beds&)> ks = nullptr;
  std::function<Score(const Params&, const Beds&)> pearson = nullptr;  // counts: sum (N - mu)^2 / mu
  bool rms = false;  // the held-out measure is sqrt(sum / n), else sum / n
  bool tabulated = false;  // FormCandidate::tabulated
};

std::size_t distinct(const std::vector<double>& v) {
  std::set<double> s(v.begin(), v.end());
  return s.size();
}

// ---- threshold (Eq. 12 and its generalisations), log-normal scatter about the law -------------

// The four threshold forms in order of their parameters: Eq. 12 (A_N), the cohesion power
// (A_N, c_phi, n_phi), that times (d / 1 mm)^p_d (A_N, c_phi, n_phi, p_d), and that with the
// root's cohesionless 1 replaced by (d / 1 mm)^(2 p_d0) (A_N, c_phi, n_phi, p_d, p_d0).
enum class ThresholdForm { eq12, cohesion_power, diameter_power, diameter_powers };

struct ThresholdPoint {
  double y, buoyant, cohesion_G, eq12_regressor;
  double ln_d_rel;  // ln(d / 1 mm), the diameter power's regressor
  double d_m, density_kg_m3;
};

std::vector<ThresholdPoint> threshold_points(const Beds& beds, const FitOptions& o) {
  std::vector<ThresholdPoint> p;
  for (const BedRecord* b : beds)
    if (b->threshold_found)
      p.push_back({b->u_star_t_m_s, (b->density_kg_m3 - o.rho_f_kg_m3) / o.rho_f_kg_m3 * o.g_m_s2 * b->diameter_m,
                   b->cohesion_G, shao_lu_regressor(b->diameter_m, b->density_kg_m3, b->cohesion_G, o.rho_f_kg_m3, o.g_m_s2),
                   std::log(b->diameter_m / common::kThresholdReferenceDiameter_m), b->diameter_m, b->density_kg_m3});
  return p;
}

// The cohesion forms' least squares reduced to sums over the campaign's (cohesion, diameter)
// points: with z = ln u*t - 0.5 ln B, x = ln(d / 1 mm) and s_k = 0.5 ln(exp(2 p_d0 x_k) +
// c_phi F_k^n_phi) at point k (p_d0 = 0 but for eq12-diameter-powers), the residual of a bed
// record is z - s_k - ln A_N (- p_d x), so at each trial shape the squares need only each
// point's count and its sums of z and x about their means. The shape searches evaluate the
// squares thousands of times a fit; this makes each evaluation cost a few transcendentals per
// point of the campaign instead of per bed record.
struct ThresholdSums {
  struct Level {
    double cohesion_G, ln_d_rel, n, z, x;  // count and sums of z - mean z and x - mean x
  };
  std::vector<Level> levels;
  double n = 0.0, z_mean = 0.0, x_mean = 0.0, zz = 0.0, xx = 0.0, xz = 0.0;  // centred sums
  bool with_diameter = false;
};

ThresholdSums threshold_sums(const std::vector<ThresholdPoint>& pts, ThresholdForm f) {
  ThresholdSums t;
  t.with_diameter = f == ThresholdForm::diameter_power || f == ThresholdForm::diameter_powers;
  t.n = static_cast<double>(pts.size());
  std::vector<double> z(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    z[i] = std::log(pts[i].y) - 0.5 * std::log(pts[i].buoyant);
    t.z_mean += z[i] / t.n;
    t.x_mean += pts[i].ln_d_rel / t.n;
  }
  std::map<std::pair<double, double>, std::size_t> level_of;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double zc = z[i] - t.z_mean, xc = pts[i].ln_d_rel - t.x_mean;
    const auto [it, fresh] = level_of.emplace(std::make_pair(pts[i].cohesion_G, pts[i].ln_d_rel), t.levels.size());
    if (fresh) t.levels.push_back({pts[i].cohesion_G, pts[i].ln_d_rel, 0.0, 0.0, 0.0});
    ThresholdSums::Level& l = t.levels[it->second];
    l.n += 1.0;
    l.z += zc;
    l.x += xc;
    t.zz += zc * zc;
    t.xx += xc * xc;
    t.xz += xc * zc;
  }
  return t;
}

// Least squares at the shape parameters (c_phi, n_phi, p_d0): ln A_N (the mean log residual; with the
// diameter power, the intercept of the residuals' line in ln(d / 1 mm)), p_d (0 without it) and
// the residual sum of squares.
struct ThresholdLs {
  double ln_A_N, p_d, ss;
};

ThresholdLs threshold_ls(const ThresholdSums& t, double c_phi, double n_phi, double p_d0 = 0.0) {
  double s_mean = 0.0;
  std::vector<double> s(t.levels.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double cohesionless = p_d0 == 0.0 ? 1.0 : std::exp(2.0 * p_d0 * t.levels[k].ln_d_rel);
    s[k] = 0.5 * std::log(cohesionless + c_phi * std::pow(t.levels[k].cohesion_G, n_phi));
    s_mean += t.levels[k].n * s[k] / t.n;
  }
  // Centred residuals r - mean r = zc - (s_k - mean s): their squares and products with xc.
  double rr = t.zz, xr = t.xz;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double sc = s[k] - s_mean;
    rr += -2.0 * sc * t.levels[k].z + t.levels[k].n * sc * sc;
    xr -= sc * t.levels[k].x;
  }
  const double slope = t.with_diameter && t.xx > 0.0 ? xr / t.xx : 0.0;
  const double mean_residual = t.z_mean - s_mean;
  return {mean_residual - slope * t.x_mean, slope, std::max(0.0, rr - slope * xr)};
}

bool fits_exponent(const std::vector<ThresholdPoint>& pts) {
  std::vector<double> f;
  for (const auto& q : pts)
    if (q.cohesion_G > 0.0) f.push_back(q.cohesion_G);
  return distinct(f) >= 2;
}

// c_phi minimising the squares at exponent n (c = 0 included).
double best_c_phi(const ThresholdSums& t, double n) {
  auto ss = [&](double c) { return threshold_ls(t, c, n).ss; };
  const double c = minimize_1d(ss, 1e-4, 1e3, true, 48);
  return ss(0.0) < ss(c) ? 0.0 : c;
}

// eq12-diameter-powers' shape (c_phi, n_phi, p_d0) by Nelder-Mead from eq12-diameter-power's
// optimum (p_d0 = 0), on ln c_phi (c_phi > 0), n_phi (held at `n` when the campaign cannot fit
// it) and p_d0, each clamped to the scheme's range; A_N and p_d by least squares at each trial.
std::array<double, 3> diameter_powers_shape(const ThresholdSums& t, double c, double n, bool fit_n) {
  gsl_quiet();
  auto clamp = [](const gsl_vector* x, bool with_n, double n_fixed) {
    std::array<double, 3> v{std::exp(std::clamp(gsl_vector_get(x, 0), std::log(1e-6), std::log(1e3))),
                            with_n ? std::clamp(gsl_vector_get(x, 2), 0.1, 4.0) : n_fixed,
                            std::clamp(gsl_vector_get(x, 1), -2.0, 3.0)};
    return v;  // c_phi, n_phi, p_d0
  };
  struct Ctx {
    const ThresholdSums* t;
    bool fit_n;
    double n;
    decltype(clamp)* cl;
  } ctx{&t, fit_n, n, &clamp};
  gsl_multimin_function fn;
  fn.n = fit_n ? 3 : 2;
  fn.params = &ctx;
  fn.f = [](const gsl_vector* x, void* p) {
    const Ctx& k = *static_cast<const Ctx*>(p);
    const auto v = (*k.cl)(x, k.fit_n, k.n);
    return threshold_ls(*k.t, v[0], v[1], v[2]).ss;
  };
  std::unique_ptr<gsl_vector, void (*)(gsl_vector*)> x(gsl_vector_alloc(fn.n), gsl_vector_free),
      step(gsl_vector_alloc(fn.n), gsl_vector_free);
  std::unique_ptr<gsl_multimin_fminimizer, void (*)(gsl_multimin_fminimizer*)> m(
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, fn.n), gsl_multimin_fminimizer_free);
  if (!m || !x || !step) throw std::runtime_error("eq12-diameter-powers: cannot allocate the simplex search");
  gsl_vector_set(x.get(), 0, std::log(std::max(c, 1e-4)));
  gsl_vector_set(x.get(), 1, 0.0);
  gsl_vector_set(step.get(), 0, 0.5);
  gsl_vector_set(step.get(), 1, 0.1);
  if (fit_n) {
    gsl_vector_set(x.get(), 2, n);
    gsl_vector_set(step.get(), 2, 0.1);
  }
  if (gsl_multimin_fminimizer_set(m.get(), &fn, x.get(), step.get()) != GSL_SUCCESS)
    throw std::runtime_error("eq12-diameter-powers: cannot start the simplex search");
  for (int it = 0; it < 5000; ++it) {
    if (gsl_multimin_fminimizer_iterate(m.get()) != GSL_SUCCESS) break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m.get()), 1e-10) == GSL_SUCCESS) break;
  }
  return clamp(gsl_multimin_fminimizer_x(m.get()), fit_n, n);
}

// The threshold laws are fitted to each (d, F_phi)'s mean threshold over its beds, the value a
// host's u*t stands for and the seed's Fig. 2-3 plot: every bed record's u*t is replaced by its
// point's mean, so a point weighs as many records as it has beds. Fitted to the records
// themselves, ln-least squares would follow each point's geometric mean, which one bed whose
// weakest grain lets go far below its siblings' pulls down (docs/physics.md, "Weak beds"). The
// likelihood and the held-out errors stay those of the bed records.
std::vector<ThresholdPoint> at_point_means(std::vector<ThresholdPoint> pts) {
  std::map<std::pair<double, double>, std::pair<double, double>> sum;  // (F, ln d) -> (sum u*t, beds)
  for (const auto& q : pts) {
    auto& s = sum[{q.cohesion_G, q.ln_d_rel}];
    s.first += q.y;
    s.second += 1.0;
  }
  for (auto& q : pts) {
    const auto& s = sum[{q.cohesion_G, q.ln_d_rel}];
    q.y = s.first / s.second;
  }
  return pts;
}

Params fit_threshold(const Beds& beds, const FitOptions& o, ThresholdForm f) {
  const auto pts = at_point_means(threshold_points(beds, o));
  if (f == ThresholdForm::eq12) {
    double ln_A_N = 0.0;
    for (const auto& q : pts) ln_A_N += std::log(q.y) - std::log(q.eq12_regressor);
    return {std::exp(ln_A_N / static_cast<double>(pts.size()))};
  }
  const ThresholdSums t = threshold_sums(pts, f);
  const bool fit_n = fits_exponent(pts);
  double n = 1.0;
  if (fit_n) n = minimize_1d([&](double e) { return threshold_ls(t, best_c_phi(t, e), e).ss; }, 0.1, 4.0, true, 24);
  double c = best_c_phi(t, n), p_d0 = 0.0;
  if (f == ThresholdForm::diameter_powers) {
    const auto v = diameter_powers_shape(t, c, n, fit_n);
    if (threshold_ls(t, v[0], v[1], v[2]).ss < threshold_ls(t, c, n).ss) {
      c = v[0];
      n = v[1];
      p_d0 = v[2];
    }
  }
  const ThresholdLs ls = threshold_ls(t, c, n, p_d0);
  if (f == ThresholdForm::cohesion_power) return {std::exp(ls.ln_A_N), c, n};
  if (f == ThresholdForm::diameter_power) return {std::exp(ls.ln_A_N), c, n, ls.p_d};
  return {std::exp(ls.ln_A_N), c, n, ls.p_d, p_d0};
}

// ln of the law's prediction without A_N and the diameter power: ln x of Eq. 12, or
// 0.5 ln(B ((d / 1 mm)^(2 p_d0) + c F^n)) (p_d0 = 0 but for eq12-diameter-powers).
double threshold_log_shape(const ThresholdPoint& q, const Params& p, ThresholdForm f) {
  if (f == ThresholdForm::eq12) return std::log(q.eq12_regressor);
  const double cohesionless = f == ThresholdForm::diameter_powers ? std::exp(2.0 * p[4] * q.ln_d_rel) : 1.0;
  return 0.5 * std::log(q.buoyant * (cohesionless + p[1] * std::pow(q.cohesion_G, p[2])));
}

double threshold_log_residual(const ThresholdPoint& q, const Params& p, ThresholdForm f) {
  const bool d_power = f == ThresholdForm::diameter_power || f == ThresholdForm::diameter_powers;
  return std::log(q.y) - std::log(p[0]) - (d_power ? p[3] * q.ln_d_rel : 0.0) - threshold_log_shape(q, p, f);
}

// The residual ln u*t - ln(law) of each bed record under parameters p, for the points pts.
using ThresholdResiduals =
    std::function<std::function<double(const ThresholdPoint&)>(const Params& p, const std::vector<ThresholdPoint>& pts)>;

// A threshold form's likelihood and held-out loss: Gaussian scatter of ln u*t about the law, its
// variance profiled out (in terms of u*t), and the squared log residual per bed record.
void set_threshold_scores(Model& m, const FitOptions& o, const ThresholdResiduals& residuals) {
  m.loglik = [o, residuals](const Params& p, const Beds& b) {
    const auto pts = threshold_points(b, o);
    const auto e = residuals(p, pts);
    double ss = 0.0, jac = 0.0;
    for (const auto& q : pts) {
      const double r = e(q);
      ss += r * r;
      jac += std::log(q.y);
    }
    const double n = static_cast<double>(pts.size());
    return Score{-0.5 * n * (kLn2Pi + std::log(ss / n) + 1.0) - jac, pts.size()};
  };
  m.loss = [o, residuals](const Params& p, const Beds& b) {
    const auto pts = threshold_points(b, o);
    const auto e = residuals(p, pts);
    Score s;
    for (const auto& q : pts) {
      const double r = e(q);
      s += Score{r * r, 1};
    }
    return s;
  };
  m.rms = true;
}

Model threshold_model(const FitOptions& o, ThresholdForm f) {
  static const char* const kNames[] = {"jia-wang-eq12", "eq12-cohesion-power", "eq12-diameter-power",
                                       "eq12-diameter-powers"};
  Model m;
  m.form = kNames[static_cast<int>(f)];
  m.names = std::vector<std::string>{"A_N", "c_phi", "n_phi", "p_d", "p_d0"};
  m.names.resize(f == ThresholdForm::eq12 ? 1 : static_cast<std::size_t>(static_cast<int>(f) + 2));
  const int shape = f == ThresholdForm::diameter_power ? 1 : (f == ThresholdForm::diameter_powers ? 2 : 0);  // p_d, p_d0
  m.k = [o, f, shape](const Beds& b) {
    return f == ThresholdForm::eq12 ? 2 : (fits_exponent(threshold_points(b, o)) ? 4 : 3) + shape;
  };
  m.identifiable = [o, f](const Beds& b) {
    const auto pts = threshold_points(b, o);
    std::vector<double> coh, dia, dia_free, dia_bonded;
    for (const auto& q : pts) {
      coh.push_back(q.cohesion_G);
      dia.push_back(q.ln_d_rel);
      (q.cohesion_G > 0.0 ? dia_bonded : dia_free).push_back(q.ln_d_rel);
    }
    const bool cohesionless = std::find(coh.begin(), coh.end(), 0.0) != coh.end();
    if (f == ThresholdForm::eq12) return pts.size() >= 2u;
    const std::size_t need = f == ThresholdForm::cohesion_power ? 3u : (f == ThresholdForm::diameter_power ? 4u : 5u);
    const bool cohesion_ok = pts.size() >= need && distinct(coh) >= 2 && cohesionless;
    if (f == ThresholdForm::cohesion_power) return cohesion_ok;
    if (f == ThresholdForm::diameter_power) return cohesion_ok && distinct(dia) >= 2;
    // p_d0 is the difference between the cohesionless and the bonded growth with d.
    return cohesion_ok && distinct(dia_free) >= 2 && distinct(dia_bonded) >= 2;
  };
  m.fit = [o, f](const Beds& b) { return fit_threshold(b, o, f); };
  set_threshold_scores(m, o, [f](const Params& p, const std::vector<ThresholdPoint>&) {
    return [&p, f](const ThresholdPoint& q) { return threshold_log_residual(q, p, f); };
  });
  return m;
}

// ---- threshold: the table (common/threshold_table.hpp), the mean threshold at each (d, F_phi) --

// Per node three values: d_m and cohesion_G (where the node sits), then its threshold u*t, NaN
// where no bed there has one.
constexpr std::size_t kThresholdNodeValues = 3;

// The table's nodes: every (diameter, cohesion) of the campaign with a threshold, by d, then F.
std::vector<std::pair<double, double>> threshold_node_keys(const Beds& all, const FitOptions& o) {
  std::set<std::pair<double, double>> keys;
  for (const ThresholdPoint& q : threshold_points(all, o)) keys.emplace(q.d_m, q.cohesion_G);
  return {keys.begin(), keys.end()};
}

// Each node's mean threshold over its beds (the value every law is fitted to, at_point_means),
// made non-decreasing in F at each diameter by pooling adjacent violators weighted by their beds
// (a bond never makes a bed easier to lift, and the format refuses a table that falls). On data
// that do not fall this is the node means themselves.
Params fit_threshold_table(const Beds& beds, const FitOptions& o, const std::vector<std::pair<double, double>>& keys) {
  std::map<std::pair<double, double>, std::pair<double, double>> sum;  // (d, F) -> (sum u*t, beds)
  for (const ThresholdPoint& q : threshold_points(beds, o)) {
    auto& v = sum[{q.d_m, q.cohesion_G}];
    v.first += q.y;
    v.second += 1.0;
  }
  Params p;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto it = sum.find(keys[i]);
    p.insert(p.end(), {keys[i].first, keys[i].second, it == sum.end() ? kNaN : it->second.first / it->second.second});
  }
  // Pool adjacent violators along each diameter's determined nodes (keys are by d, then F).
  struct Block {
    double mean, weight;
    std::size_t first, last;  // node indices
  };
  for (std::size_t begin = 0; begin < keys.size();) {
    std::size_t end = begin;
    while (end < keys.size() && keys[end].first == keys[begin].first) ++end;
    std::vector<Block> blocks;
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(p[i * kThresholdNodeValues + 2])) continue;
      blocks.push_back({p[i * kThresholdNodeValues + 2], sum[keys[i]].second, i, i});
      while (blocks.size() > 1 && blocks[blocks.size() - 2].mean > blocks.back().mean) {
        Block b = blocks.back();
        blocks.pop_back();
        Block& a = blocks.back();
        a.mean = (a.mean * a.weight + b.mean * b.weight) / (a.weight + b.weight);
        a.weight += b.weight;
        a.last = b.last;
      }
    }
    for (const Block& b : blocks)
      for (std::size_t i = b.first; i <= b.last; ++i)
        if (std::isfinite(p[i * kThresholdNodeValues + 2])) p[i * kThresholdNodeValues + 2] = b.mean;
    begin = end;
  }
  return p;
}

std::size_t determined_threshold_nodes(const Params& p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + kThresholdNodeValues <= p.size(); i += kThresholdNodeValues)
    n += std::isfinite(p[i + 2]) ? 1 : 0;
  return n;
}

common::ThresholdTable threshold_table_of(const Params& p, double density_kg_m3, const FitOptions& o) {
  std::vector<common::ThresholdNode> nodes;
  for (std::size_t i = 0; i + kThresholdNodeValues <= p.size(); i += kThresholdNodeValues)
    if (std::isfinite(p[i + 2])) nodes.push_back({p[i], p[i + 1], p[i + 2]});
  return common::threshold_table(nodes, density_kg_m3, o.rho_f_kg_m3, o.g_m_s2);
}

Model threshold_table_model(const Beds& all, const FitOptions& o) {
  const auto keys = threshold_node_keys(all, o);
  Model m;
  m.form = "threshold-table";
  m.tabulated = true;
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (const char* v : {"d_m", "cohesion_G", "u_star_t_m_s"}) m.names.push_back("nodes/" + std::to_string(i) + "/" + v);
  m.fit = [o, keys](const Beds& b) { return fit_threshold_table(b, o, keys); };
  m.k = [fit = m.fit](const Beds& b) { return static_cast<int>(determined_threshold_nodes(fit(b))) + 1; };
  m.identifiable = [fit = m.fit](const Beds& b) { return determined_threshold_nodes(fit(b)) > 0; };
  set_threshold_scores(m, o, [o](const Params& p, const std::vector<ThresholdPoint>& pts) {
    const common::ThresholdTable t = threshold_table_of(p, pts.empty() ? 0.0 : pts.front().density_kg_m3, o);
    return [t, o](const ThresholdPoint& q) {
      return std::log(q.y) -
             std::log(common::threshold_table_m_s(t, q.d_m, q.cohesion_G, q.density_kg_m3, o.rho_f_kg_m3, o.g_m_s2));
    };
  });
  return m;
}

// ---- rate (Eq. 13, the ratio power and the threshold power), Poisson counts ------------------

struct RateDatum {
  double count, exposure, u, ut, d;
  double ut_over_fall;  // u*t / sqrt(g d), the threshold power's regressor
};

// The three rate forms in order of their parameters: Eq. 13 (xi), times (u*/u*t)^m (xi, m), times
// (u*t / sqrt(g d))^q as well (xi, m, q).
enum class RateForm { eq13, ratio_power, threshold_power };

// The threshold the rate law is read with: the selected threshold law's prediction for the
// bed's (material, d, F_phi), as a host computes it from the scheme.
using ThresholdOf = std::function<double(const BedRecord&)>;

// The rate points the rate laws are fitted to and judged on, with their counts and exposures
// (area x window; the rate's uncertainty is sqrt(max(count, 1)) / exposure,
// dem/experiment/rate_measurement.cpp): at each (d, F_phi), its steady points above the
// threshold where they span two u* or more, else all its points above the threshold. The laws
// are the steady rate a host's saltation sees, and a window that failed the steadiness tests
// (docs/physics.md, "Rate") measured a rate that changed within it; a (d, F_phi) whose steady
// runs cannot determine a power keeps all its runs.
std::vector<RateDatum> rate_data(const Beds& beds, const ThresholdOf& ut_of, double g) {
  struct Point {
    const RatePoint* r;
    const BedRecord* b;
    double ut;
  };
  std::map<std::pair<double, double>, std::vector<Point>> at;
  for (const BedRecord* b : beds) {
    const double ut = ut_of(*b);
    for (const RatePoint& r : b->rates)
      if (r.u_star_m_s > ut && r.rate_sigma_per_m2_s > 0.0) at[{b->diameter_m, b->cohesion_G}].push_back({&r, b, ut});
  }
  std::vector<RateDatum> out;
  for (const auto& [key, points] : at) {
    std::vector<double> steady_u;
    for (const Point& p : points)
      if (p.r->steady) steady_u.push_back(p.r->u_star_m_s);
    const bool steady_only = distinct(steady_u) >= 2;
    for (const Point& p : points) {
      if (steady_only && !p.r->steady) continue;
      const PoissonCount c = poisson_count(p.r->rate_per_m2_s, p.r->rate_sigma_per_m2_s);
      out.push_back({c.count, c.exposure, p.r->u_star_m_s, p.ut, p.b->diameter_m, p.ut / std::sqrt(g * p.b->diameter_m)});
    }
  }
  return out;
}

// Parameters in the forms' order; absent exponents are 0.
struct RateParams {
  double xi = 0.0, m = 0.0, q = 0.0;
};

RateParams rate_params(const Params& p, RateForm f) {
  return {p[0], f == RateForm::eq13 ? 0.0 : p[1], f == RateForm::threshold_power ? p[2] : 0.0};
}

double rate_mean_count(const RateDatum& d, const RateParams& p) {
  return d.exposure * rate_ratio_power(p.xi, p.m, d.u, d.ut, d.d) * std::pow(d.ut_over_fall, p.q);
}

// xi maximising the Poisson likelihood at exponents (m, q): sum N / sum E g.
double rate_xi(const std::vector<RateDatum>& pts, double m, double q) {
  double num = 0.0, den = 0.0;
  for (const auto& d : pts) {
    num += d.count;
    den += rate_mean_count(d, {1.0, m, q});
  }
  return num / den;
}

Score rate_loglik(const std::vector<RateDatum>& pts, const RateParams& p) {
  Score s;
  for (const auto& d : pts) {
    const double mu = rate_mean_count(d, p);
    s += Score{d.count * std::log(mu) - mu - std::lgamma(d.count + 1.0), 1};
  }
  return s;
}

// The exponent m maximising the likelihood at q (xi profiled out), on m's scheme range.
double rate_best_m(const std::vector<RateDatum>& pts, double q) {
  return minimize_1d([&](double x) { return -rate_loglik(pts, {rate_xi(pts, x, q), x, q}).sum; }, kExponentLo,
                     kExponentHi, false, 61);
}

// eq13-threshold-power is a Poisson regression with a log link: ln mu = ln(E Eq13(xi = 1)) +
// ln xi + m ln(u*/u*t) + q ln(u*t / sqrt(g d)), whose log-likelihood is concave in (ln xi, m, q).
// Newton's method with step halving finds its maximum in a few steps; nullopt when it does not
// converge or leaves the scheme's ranges of m and q, and the caller searches on the ranges.
std::optional<RateParams> rate_threshold_power_newton(const std::vector<RateDatum>& pts) {
  const std::size_t n = pts.size();
  std::vector<double> off(n), x1(n), x2(n);
  double count = 0.0, base = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const RateDatum& d = pts[i];
    const double b = rate_mean_count(d, {1.0, 0.0, 0.0});
    if (!(b > 0.0)) return std::nullopt;
    off[i] = std::log(b);
    x1[i] = std::log(d.u / d.ut);
    x2[i] = std::log(d.ut_over_fall);
    count += d.count;
    base += b;
  }
  if (!(count > 0.0)) return std::nullopt;
  auto loglik = [&](const std::array<double, 3>& c) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double eta = off[i] + c[0] + c[1] * x1[i] + c[2] * x2[i];
      s += pts[i].count * eta - std::exp(eta);
    }
    return s;
  };
  std::array<double, 3> c{std::log(count / base), 0.0, 0.0};
  double ll = loglik(c);
  for (int it = 0; it < 100; ++it) {
    double gr[3] = {0, 0, 0}, h[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (std::size_t i = 0; i < n; ++i) {
      const double v[3] = {1.0, x1[i], x2[i]};
      const double mu = std::exp(off[i] + c[0] + c[1] * x1[i] + c[2] * x2[i]);
      for (int a = 0; a < 3; ++a) {
        gr[a] += (pts[i].count - mu) * v[a];
        for (int b = 0; b < 3; ++b) h[a][b] += mu * v[a] * v[b];
      }
    }
    // Solve h step = gr (h is the Fisher information, symmetric positive definite when the data
    // determine the form) by Cramer's rule.
    auto det3 = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double dt = det3(h);
    if (!(std::fabs(dt) > 0.0) || !std::isfinite(dt)) return std::nullopt;
    std::array<double, 3> step{};
    for (int k = 0; k < 3; ++k) {
      double m[3][3];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m[a][b] = b == k ? gr[a] : h[a][b];
      step[static_cast<std::size_t>(k)] = det3(m) / dt;
    }
    double f = 1.0, next_ll = 0.0;
    std::array<double, 3> next{};
    for (int half = 0; half < 40; ++half, f *= 0.5) {
      for (std::size_t k = 0; k < 3; ++k) next[k] = c[k] + f * step[k];
      next_ll = loglik(next);
      if (next_ll >= ll) break;
    }
    if (!(next_ll >= ll)) return std::nullopt;
    const bool done = std::fabs(next[1] - c[1]) + std::fabs(next[2] - c[2]) < 1e-12 &&
                      std::fabs(next[0] - c[0]) < 1e-12 * std::max(1.0, std::fabs(c[0]));
    c = next;
    ll = next_ll;
    if (done) {
      const common::Range range = common::Range::closed(kExponentLo, kExponentHi);
      if (!range.contains(c[1]) || !range.contains(c[2])) return std::nullopt;
      return RateParams{std::exp(c[0]), c[1], c[2]};
    }
  }
  return std::nullopt;
}

Model rate_model(RateForm form, const ThresholdOf& ut_of, double g) {
  static const char* const kNames[] = {"shao-2008-eq13", "eq13-ratio-power", "eq13-threshold-power"};
  const int k = static_cast<int>(form) + 1;
  Model m;
  m.form = kNames[k - 1];
  m.names = std::vector<std::string>{"xi", "m", "q"};
  m.names.resize(static_cast<std::size_t>(k));
  m.k = [k](const Beds&) { return k; };
  m.identifiable = [form, ut_of, g](const Beds& b) {
    const auto pts = rate_data(b, ut_of, g);
    std::vector<double> ratio, level;
    double n = 0.0;
    for (const auto& q : pts) {
      ratio.push_back(std::round(1e6 * q.u / q.ut));
      level.push_back(std::round(1e6 * std::log(q.ut_over_fall)));
      n += q.count;
    }
    if (!(n > 0.0) || pts.size() < static_cast<std::size_t>(form == RateForm::eq13 ? 1 : 2 * static_cast<int>(form) + 1))
      return false;
    if (form != RateForm::eq13 && distinct(ratio) < 2) return false;
    return form != RateForm::threshold_power || distinct(level) >= 2;
  };
  m.fit = [form, ut_of, g](const Beds& b) {
    const auto pts = rate_data(b, ut_of, g);
    if (form == RateForm::eq13) return Params{rate_xi(pts, 0.0, 0.0)};
    if (form == RateForm::ratio_power) {
      const double e = rate_best_m(pts, 0.0);
      return Params{rate_xi(pts, e, 0.0), e};
    }
    if (const auto p = rate_threshold_power_newton(pts)) return Params{p->xi, p->m, p->q};
    const double q = minimize_1d(
        [&](double x) {
          const double e = rate_best_m(pts, x);
          return -rate_loglik(pts, {rate_xi(pts, e, x), e, x}).sum;
        },
        kExponentLo, kExponentHi, false, 31);
    const double e = rate_best_m(pts, q);
    return Params{rate_xi(pts, e, q), e, q};
  };
  m.loglik = [form, ut_of, g](const Params& p, const Beds& b) {
    return rate_loglik(rate_data(b, ut_of, g), rate_params(p, form));
  };
  m.pearson = [form, ut_of, g](const Params& p, const Beds& b) {
    Score s;
    for (const auto& q : rate_data(b, ut_of, g)) {
      const double mu = rate_mean_count(q, rate_params(p, form));
      s += Score{(q.count - mu) * (q.count - mu) / mu, 1};
    }
    return s;
  };
  // Poisson deviance per point.
  m.loss = [form, ut_of, g](const Params& p, const Beds& b) {
    Score s;
    for (const auto& q : rate_data(b, ut_of, g)) {
      const double mu = rate_mean_count(q, rate_params(p, form));
      s += Score{2.0 * ((q.count > 0.0 ? q.count * std::log(q.count / mu) : 0.0) - (q.count - mu)), 1};
    }
    return s;
  };
  return m;
}

// ---- take-off speed: median line a + b u* with a lognormal or Weibull spread about it ----------

// The median line through the (d, cohesion, u* level) groups' medians, weights n: for the
// lognormal the exp of the mean log speed, as the seed-form fit does (scheme_fit.cpp); for the
// Weibull, whose exp(E ln V) lies below its median by exp(-(gamma + ln ln 2)/k), the sample
// median. {NaN, NaN} when undetermined.
std::pair<double, double> speed_line(const Beds& beds, const FitOptions& o, bool weibull) {
  struct Group {
    std::vector<double> v;
    double u_sum = 0.0;
  };
  std::map<std::tuple<double, double, std::size_t>, Group> g;
  for (const BedRecord* b : beds)
    for (std::size_t j = 0; j < b->rates.size(); ++j)
      for (const Takeoff& t : b->rates[j].takeoffs)
        if (t.speed_m_s > 0.0) {
          Group& gr = g[{b->diameter_m, b->cohesion_G, j}];
          gr.v.push_back(t.speed_m_s);
          gr.u_sum += b->rates[j].u_star_m_s;
        }
  std::vector<double> u, med, w;
  for (auto& [key, gr] : g) {
    const std::size_t n = gr.v.size();
    if (n < o.min_group_takeoffs) continue;
    u.push_back(gr.u_sum / static_cast<double>(n));
    double m = 0.0;
    if (weibull) {
      std::sort(gr.v.begin(), gr.v.end());
      m = n % 2 ? gr.v[n / 2] : 0.5 * (gr.v[n / 2 - 1] + gr.v[n / 2]);
    } else {
      for (double v : gr.v) m += std::log(v);
      m = std::exp(m / static_cast<double>(n));
    }
    med.push_back(m);
    w.push_back(static_cast<double>(n));
  }
  if (distinct(u) < 2) return {kNaN, kNaN};
  const LineFit l = fit_line(u, med, w);
  return {l.a, l.b};
}

// Speeds over the line's median at their u*, and sum ln median (the likelihood's Jacobian).
std::vector<double> speed_ratios(const Beds& beds, double a, double b, double& ln_median_sum) {
  std::vector<double> r;
  ln_median_sum = 0.0;
  for (const BedRecord* bed : beds)
    for (const RatePoint& q : bed->rates) {
      const double med = a + b * q.u_star_m_s;
      if (!(med > 0.0)) continue;
      for (const Takeoff& t : q.takeoffs)
        if (t.speed_m_s > 0.0) {
          r.push_back(t.speed_m_s / med);
          ln_median_sum += std::log(med);
        }
    }
  return r;
}

// ln pdf of a unit-median ratio: lognormal (sigma_ln) or Weibull (shape k).
double unit_median_log_pdf(double r, double shape, bool weibull) {
  if (weibull) return weibull_log_pdf(r, std::pow(std::log(2.0), -1.0 / shape), shape);
  const double z = std::log(r) / shape;
  return -std::log(r) - std::log(shape) - 0.5 * kLn2Pi - 0.5 * z * z;
}

Score speed_loglik(const Params& p, const Beds& b, bool weibull) {
  double jac = 0.0;
  const auto r = speed_ratios(b, p[0], p[1], jac);
  Score s{-jac, r.size()};
  for (double v : r) s.sum += unit_median_log_pdf(v, p[2], weibull);
  return s;
}

Model speed_model(const FitOptions& o, bool weibull) {
  Model m;
  m.form = weibull ? "weibull" : "lognormal";
  m.names = {"a_m_s", "b", weibull ? "shape_k" : "sigma_ln"};
  m.k = [](const Beds&) { return 3; };
  m.identifiable = [o, weibull](const Beds& b) {
    const auto [a, bb] = speed_line(b, o, weibull);
    double jac = 0.0;
    return std::isfinite(a) && speed_ratios(b, a, bb, jac).size() >= 2;
  };
  m.fit = [o, weibull](const Beds& b) {
    const auto [a, bb] = speed_line(b, o, weibull);
    double jac = 0.0;
    const auto r = speed_ratios(b, a, bb, jac);
    if (weibull) return Params{a, bb, fit_weibull_unit_median(r, false).shape_k};
    double ss = 0.0;
    for (double v : r) ss += std::log(v) * std::log(v);
    return Params{a, bb, std::sqrt(ss / static_cast<double>(r.size()))};
  };
  m.loglik = [weibull](const Params& p, const Beds& b) { return speed_loglik(p, b, weibull); };
  m.loss = [weibull](const Params& p, const Beds& b) {
    Score s = speed_loglik(p, b, weibull);
    s.sum = -s.sum;
    return s;
  };
  m.ks = [weibull](const Params& p, const Beds& b) {
    double jac = 0.0;
    const auto r = speed_ratios(b, p[0], p[1], jac);
    const double k = p[2], sc = std::pow(std::log(2.0), -1.0 / k);
    if (weibull) return ks_test(r, [sc, k](double v) { return weibull_cdf(v, sc, k); }).p_value;
    return ks_test(r, [k](double v) { return lognormal_cdf(v, 1.0, k); }).p_value;
  };
  return m;
}

// ---- take-off angle alpha: lognormal or Weibull, all take-offs with alpha > 0 pooled ----------

std::size_t takeoff_count(const Beds& beds) {
  std::size_t n = 0;
  for (const BedRecord* b : beds)
    for (const RatePoint& r : b->rates) n += r.takeoffs.size();
  return n;
}

std::vector<double> alphas(const Beds& beds) {
  std::vector<double> a;
  a.reserve(takeoff_count(beds));
  for (const BedRecord* b : beds)
    for (const RatePoint& r : b->rates)
      for (const Takeoff& t : r.takeoffs)
        if (t.alpha_rad > 0.0) a.push_back(t.alpha_rad);
  return a;
}

// At least n take-offs with alpha > 0 (without collecting them).
bool has_alphas(const Beds& beds, std::size_t n) {
  std::size_t k = 0;
  for (const BedRecord* b : beds)
    for (const RatePoint& r : b->rates)
      for (const Takeoff& t : r.takeoffs)
        if (t.alpha_rad > 0.0 && ++k >= n) return true;
  return false;
}

Score alpha_loglik(const Params& p, const Beds& b, bool weibull) {
  Score s;
  for (double x : alphas(b)) {
    double l;
    if (weibull) {
      l = weibull_log_pdf(x, p[0], p[1]);
    } else {
      const double z = std::log(x / p[0]) / p[1];
      l = -std::log(x) - std::log(p[1]) - 0.5 * kLn2Pi - 0.5 * z * z;
    }
    s += Score{l, 1};
  }
  return s;
}

Model alpha_model(bool weibull) {
  Model m;
  m.form = weibull ? "weibull" : "lognormal";
  m.names = weibull ? std::vector<std::string>{"scale_rad", "shape_k"} : std::vector<std::string>{"median_rad", "sigma_ln"};
  m.k = [](const Beds&) { return 2; };
  m.identifiable = [](const Beds& b) { return has_alphas(b, 2); };
  m.fit = [weibull](const Beds& b) {
    const auto a = alphas(b);
    if (weibull) {
      const WeibullFit f = fit_weibull(a, false);
      return Params{f.scale, f.shape_k};
    }
    const LognormalFit f = fit_lognormal(a, false);
    return Params{f.median, f.sigma_ln};
  };
  m.loglik = [weibull](const Params& p, const Beds& b) { return alpha_loglik(p, b, weibull); };
  m.loss = [weibull](const Params& p, const Beds& b) {
    Score s = alpha_loglik(p, b, weibull);
    s.sum = -s.sum;
    return s;
  };
  m.ks = [weibull](const Params& p, const Beds& b) {
    const double p0 = p[0], p1 = p[1];
    if (weibull) return ks_test(alphas(b), [p0, p1](double v) { return weibull_cdf(v, p0, p1); }).p_value;
    return ks_test(alphas(b), [p0, p1](double v) { return lognormal_cdf(v, p0, p1); }).p_value;
  };
  return m;
}

// ---- rate: the power table (common/rate_table.hpp), a power law at each (d, F_phi) -------------

// The table's nodes: every (diameter, cohesion) of the campaign, in order, each with one of its
// bed records (the selected threshold law's prediction there is the node's threshold).
struct TableNodes {
  std::vector<std::pair<double, double>> keys;
  std::vector<const BedRecord*> example;
};

TableNodes table_nodes(const Beds& beds) {
  std::map<std::pair<double, double>, const BedRecord*> m;
  for (const BedRecord* b : beds) m.emplace(std::make_pair(b->diameter_m, b->cohesion_G), b);
  TableNodes t;
  for (const auto& [k, b] : m) {
    t.keys.push_back(k);
    t.example.push_back(b);
  }
  return t;
}

// Per node five values: d_m, cohesion_G and T = u*t / sqrt(g d) (where the node sits), then the
// fitted rate at the threshold N_t and power b, NaN where the beds do not determine them.
constexpr std::size_t kNodeValues = 5;

// Each node's N_t and b by Poisson likelihood of its rate points (rate_data):
// ln mu = ln E + ln N_t + b ln(u*/u*t) (stats: fit_poisson_line). A node whose points do not
// determine a power, or whose power leaves the scheme's range, stays NaN.
Params fit_rate_table(const Beds& beds, const TableNodes& nodes, const ThresholdOf& ut_of, double g) {
  Params p;
  for (std::size_t i = 0; i < nodes.keys.size(); ++i) {
    const auto [d, coh] = nodes.keys[i];
    Beds at;
    for (const BedRecord* b : beds)
      if (b->diameter_m == d && b->cohesion_G == coh) at.push_back(b);
    std::vector<PoissonCount> counts;
    std::vector<double> x;
    for (const RateDatum& q : rate_data(at, ut_of, g)) {
      counts.push_back({q.count, q.exposure});
      x.push_back(std::log(q.u / q.ut));
    }
    double n_t = kNaN, b = kNaN;
    try {
      const PoissonLineFit f = fit_poisson_line(counts, x);
      if (common::Range::closed(kExponentLo, kExponentHi).contains(f.b)) {
        n_t = std::exp(f.a);
        b = f.b;
      }
    } catch (const std::exception&) {
      // fewer than two u* above the threshold, or no counts: the node is not determined
    }
    p.insert(p.end(), {d, coh, ut_of(*nodes.example[i]) / std::sqrt(g * d), n_t, b});
  }
  return p;
}

std::size_t determined_nodes(const Params& p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + kNodeValues <= p.size(); i += kNodeValues) n += std::isfinite(p[i + 3]) ? 1 : 0;
  return n;
}

common::RateTable table_of(const Params& p, double g) {
  std::vector<common::RateNode> nodes;
  for (std::size_t i = 0; i + kNodeValues <= p.size(); i += kNodeValues)
    if (std::isfinite(p[i + 3])) nodes.push_back({p[i], p[i + 2], p[i + 3], p[i + 4]});
  return common::rate_table(nodes, g);
}

Model rate_table_model(const Beds& all, const ThresholdOf& ut_of, double g) {
  const TableNodes nodes = table_nodes(all);
  Model m;
  m.form = "power-table";
  m.tabulated = true;
  for (std::size_t i = 0; i < nodes.keys.size(); ++i)
    for (const char* v : {"d_m", "cohesion_G", "threshold_over_sqrt_gd", "rate_at_threshold_per_m2_s", "exponent"})
      m.names.push_back("nodes/" + std::to_string(i) + "/" + v);
  m.fit = [nodes, ut_of, g](const Beds& b) { return fit_rate_table(b, nodes, ut_of, g); };
  m.k = [fit = m.fit](const Beds& b) { return static_cast<int>(2 * determined_nodes(fit(b))); };
  m.identifiable = [fit = m.fit](const Beds& b) { return determined_nodes(fit(b)) > 0; };
  // The mean count of every rate point of rate_data under the table `p`.
  auto means = [ut_of, g](const Params& p, const Beds& b, const std::function<void(const RateDatum&, double)>& use) {
    const common::RateTable t = table_of(p, g);
    for (const RateDatum& q : rate_data(b, ut_of, g)) use(q, q.exposure * common::rate_power_table(t, g, q.u, q.ut, q.d));
  };
  m.loglik = [means](const Params& p, const Beds& b) {
    Score s;
    means(p, b, [&](const RateDatum& q, double mu) {
      s += Score{q.count * std::log(mu) - mu - std::lgamma(q.count + 1.0), 1};
    });
    return s;
  };
  m.pearson = [means](const Params& p, const Beds& b) {
    Score s;
    means(p, b, [&](const RateDatum& q, double mu) { s += Score{(q.count - mu) * (q.count - mu) / mu, 1}; });
    return s;
  };
  m.loss = [means](const Params& p, const Beds& b) {
    Score s;
    means(p, b, [&](const RateDatum& q, double mu) {
      s += Score{2.0 * ((q.count > 0.0 ? q.count * std::log(q.count / mu) : 0.0) - (q.count - mu)), 1};
    });
    return s;
  };
  return m;
}

// ---- held-out splits, bootstrap, selection ------------------------------------------------------

using SplitKey = std::function<std::string(const BedRecord&, std::size_t)>;

std::string bed_unit(const BedRecord& b, std::size_t i) {
  return b.bed_key.empty() ? "#" + std::to_string(i) : b.bed_key;
}

// The held-out measure leaving each group of `key` out in turn (those `may_leave_out` allows);
// NaN when a training set cannot determine the form.
double heldout(const Model& m, const Beds& beds, const SplitKey& key,
               const std::function<bool(const BedRecord&)>& may_leave_out = nullptr) {
  std::set<std::string> groups;
  for (std::size_t i = 0; i < beds.size(); ++i)
    if (!may_leave_out || may_leave_out(*beds[i])) groups.insert(key(*beds[i], i));
  Score total;
  for (const std::string& g : groups) {
    Beds train, test;
    for (std::size_t i = 0; i < beds.size(); ++i) (key(*beds[i], i) == g ? test : train).push_back(beds[i]);
    if (!m.identifiable(train)) return kNaN;
    total += m.loss(m.fit(train), test);
  }
  if (total.n == 0) return kNaN;
  const double mean = total.sum / static_cast<double>(total.n);
  return m.rms ? std::sqrt(mean) : mean;
}

struct Splits {
  bool bed = false, cohesion = false, diameter = false;
};

Splits splits_of(const Beds& beds, const SelectionRule& rule) {
  std::set<std::string> units;
  std::vector<double> coh, dia;
  for (std::size_t i = 0; i < beds.size(); ++i) {
    units.insert(bed_unit(*beds[i], i));
    coh.push_back(beds[i]->cohesion_G);
    dia.push_back(beds[i]->diameter_m);
  }
  return {units.size() >= rule.min_physical_beds, distinct(coh) > 2, distinct(dia) > 2};
}

FormCandidate evaluate(const Model& m, const Beds& beds, const Splits& sp) {
  FormCandidate c;
  c.form = m.form;
  c.tabulated = m.tabulated;
  c.identifiable = m.identifiable(beds);
  const double nan = kNaN;
  c.log_likelihood = c.aic = c.bic = c.heldout_bed = c.heldout_cohesion = c.heldout_diameter = nan;
  if (!c.identifiable) return c;
  const Params p = m.fit(beds);
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    FormParameter fp{m.names[i], {}};
    fp.estimate.value = p[i];
    fp.estimate.ci = {nan, nan};
    c.params.push_back(fp);
  }
  const Score ll = m.loglik(p, beds);
  c.k = m.k(beds);
  c.n = ll.n;
  c.log_likelihood = ll.sum;
  c.aic = aic(ll.sum, c.k);
  c.bic = bic(ll.sum, c.k, ll.n);
  if (sp.bed) c.heldout_bed = heldout(m, beds, bed_unit);
  // The cohesionless level anchors A_N of every form: only the cohesive levels are left out.
  if (sp.cohesion)
    c.heldout_cohesion = heldout(
        m, beds, [](const BedRecord& b, std::size_t) { return std::to_string(b.cohesion_G); },
        [](const BedRecord& b) { return b.cohesion_G > 0.0; });
  if (sp.diameter)
    c.heldout_diameter = heldout(m, beds, [](const BedRecord& b, std::size_t) { return std::to_string(b.diameter_m); });
  if (m.ks) c.ks_p = m.ks(p, beds);
  if (m.pearson) {
    const Score x2 = m.pearson(p, beds);
    c.dispersion = x2.n > static_cast<std::size_t>(c.k) ? x2.sum / static_cast<double>(x2.n - c.k) : 1.0;
  }
  return c;
}

// Counts over-dispersed beyond Poisson (the beds of one case differ by more than counting
// noise): QAIC = 2 (k + 1) - 2 ln L / phi and QBIC likewise, phi the Pearson chi^2 / (n - k) of
// the largest candidate (Burnham & Anderson 2002, Sec. 6.2), at least 1.
void quasi_criteria(std::vector<FormCandidate>& cs) {
  const FormCandidate* big = nullptr;
  for (const FormCandidate& c : cs)
    if (c.identifiable && (!big || c.k > big->k)) big = &c;
  if (!big) return;
  const double phi = std::max(1.0, big->dispersion);
  for (FormCandidate& c : cs) {
    if (!c.identifiable) continue;
    c.dispersion = phi;
    c.aic = 2.0 * (c.k + 1) - 2.0 * c.log_likelihood / phi;
    c.bic = (c.k + 1) * std::log(static_cast<double>(c.n)) - 2.0 * c.log_likelihood / phi;
  }
}

// 95% intervals of a selected form's parameters: refits on resamples of whole physical beds.
void bootstrap_intervals(const Model& m, const Beds& beds, const FitOptions& o, std::uint64_t salt,
                         FormCandidate& c) {
  std::map<std::string, Beds> by_unit;
  for (std::size_t i = 0; i < beds.size(); ++i) by_unit[bed_unit(*beds[i], i)].push_back(beds[i]);
  std::vector<const Beds*> units;
  for (const auto& [k, v] : by_unit) units.push_back(&v);
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>((o.bootstrap_seed ^ salt) & 0xffffffffull));
  std::vector<std::vector<double>> cols(c.params.size());
  for (int r = 0; r < o.bootstrap_replicates; ++r) {
    Beds pick;
    for (std::size_t k = 0; k < units.size(); ++k) {
      const Beds* u = units[gsl_rng_uniform_int(rng.get(), units.size())];
      pick.insert(pick.end(), u->begin(), u->end());
    }
    if (!m.identifiable(pick)) continue;
    const Params p = m.fit(pick);
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (std::isfinite(p[i])) cols[i].push_back(p[i]);  // a table node the replicate misses
  }
  for (std::size_t i = 0; i < cols.size(); ++i) {
    Estimate& e = c.params[i].estimate;
    e.samples = c.n;
    e.beds = units.size();
    if (!cols[i].empty() && cols[i].size() * 2 >= static_cast<std::size_t>(o.bootstrap_replicates))
      e.ci = percentile_interval(cols[i], expanded_level(o.level, units.size()));
  }
}

// held-out error of b not above a's in every split both have.
bool heldout_no_worse(const FormCandidate& b, const FormCandidate& a) {
  const double hb[] = {b.heldout_bed, b.heldout_cohesion, b.heldout_diameter};
  const double ha[] = {a.heldout_bed, a.heldout_cohesion, a.heldout_diameter};
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(ha[i])) continue;
    if (!std::isfinite(hb[i]) || hb[i] > ha[i]) return false;
    any = true;
  }
  return any;
}

// Whether `law` lacks fit against `table`, a table of the campaign's nodes: the likelihood-ratio
// statistic 2 (ln L table - ln L law) / phi exceeds the chi-square quantile of
// SelectionRule::table_lack_of_fit_p with the difference in parameters (phi the rates'
// over-dispersion, 1 for thresholds). At a node the threshold table is the saturated model, which
// nests every threshold law: this is the classical lack-of-fit test of a regression with
// replicates (Draper & Smith 1998, Sec. 2.1), for the rates the same statistic as evidence.
bool lacks_fit(const FormCandidate& law, const FormCandidate& table, const SelectionRule& rule) {
  const int dk = table.k - law.k;
  if (dk <= 0) return table.log_likelihood > law.log_likelihood;
  const double stat = 2.0 * (table.log_likelihood - law.log_likelihood) / std::max(1.0, table.dispersion);
  return stat > gsl_cdf_chisq_Qinv(rule.table_lack_of_fit_p, static_cast<double>(dk));
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Applies the rule (SelectionRule) to the candidates of one law; writes the reason.
void choose(LawSelection& ls, const Splits& sp, const SelectionRule& rule) {
  const FormCandidate& seed = ls.candidates[0];
  ls.selected = 0;
  if (!sp.bed) {
    ls.reason = "seed form kept: fewer than " + std::to_string(rule.min_physical_beds) +
                " beds, too few to hold one out";
    return;
  }
  if (!seed.identifiable) {
    ls.reason = "seed form kept: the results do not determine it";
    return;
  }
  // The laws first, then the tables: a table must pass the rule against the seed's form and
  // show that the law it replaces lacks fit (lacks_fit).
  auto best_of = [&](bool tables, std::size_t start) {
    std::size_t best = start;
    for (std::size_t j = 1; j < ls.candidates.size(); ++j) {
      const FormCandidate& c = ls.candidates[j];
      if (c.tabulated != tables || !c.identifiable || !(c.aic <= seed.aic - rule.min_aic_gain) ||
          !heldout_no_worse(c, seed) || (tables && !lacks_fit(ls.candidates[start], c, rule)))
        continue;
      if (best == start || c.aic < ls.candidates[best].aic) best = j;
    }
    return best;
  };
  const std::size_t law = best_of(false, 0);
  ls.selected = best_of(true, law);
  if (ls.selected == 0) {
    ls.reason = "seed form kept: no candidate has AIC at least " + fmt(rule.min_aic_gain) +
                " below it together with a held-out error no larger";
    return;
  }
  const FormCandidate& c = ls.candidates[ls.selected];
  ls.reason = c.form + " selected: AIC " + fmt(c.aic) + " against " + fmt(seed.aic) + ", held-out (bed) " +
              fmt(c.heldout_bed) + " against " + fmt(seed.heldout_bed);
  if (law != 0 && law != ls.selected)
    ls.reason += "; the law " + ls.candidates[law].form + " lacks fit against it (ln L " +
                 fmt(ls.candidates[law].log_likelihood) + " against " + fmt(c.log_likelihood) + ")";
}

LawSelection select_law(Law law, const std::vector<Model>& models, const std::string& measure, const Beds& beds,
                        const FitOptions& o, const SelectionRule& rule) {
  LawSelection ls;
  ls.law = law;
  ls.heldout_measure = measure;
  const Splits sp = splits_of(beds, rule);
  for (const Model& m : models) ls.candidates.push_back(evaluate(m, beds, sp));
  if (law == Law::rate) quasi_criteria(ls.candidates);
  choose(ls, sp, rule);
  // Intervals for what a version 2 file writes from the candidate: a selected alternative, and
  // the seed's threshold and rate forms (refitted here with the selected threshold law); the
  // seed's shapes are written from the seed-form fit's own intervals.
  const bool written = ls.selected != 0 || law == Law::threshold || law == Law::rate;
  if (written && ls.candidates[ls.selected].identifiable) {
    const std::uint64_t salt = common::fnv1a64(beds.front()->material + "/" + models[ls.selected].form +
                                               std::to_string(static_cast<int>(law)));
    bootstrap_intervals(models[ls.selected], beds, o, salt, ls.candidates[ls.selected]);
  }
  return ls;
}

// The selected threshold law's prediction per bed record (NaN when it is undetermined).
ThresholdOf threshold_of(const FormCandidate& c, const FitOptions& o) {
  if (!c.identifiable) return [](const BedRecord&) { return kNaN; };
  std::vector<double> p;
  for (const FormParameter& fp : c.params) p.push_back(fp.estimate.value);
  if (c.form == "threshold-table")
    return [p, o](const BedRecord& b) {
      return common::threshold_table_m_s(threshold_table_of(p, b.density_kg_m3, o), b.diameter_m, b.cohesion_G,
                                         b.density_kg_m3, o.rho_f_kg_m3, o.g_m_s2);
    };
  if (c.form == "jia-wang-eq12")
    return [p, o](const BedRecord& b) {
      return p[0] * shao_lu_regressor(b.diameter_m, b.density_kg_m3, b.cohesion_G, o.rho_f_kg_m3, o.g_m_s2);
    };
  const double p_d = c.form == "eq12-diameter-power" || c.form == "eq12-diameter-powers" ? p[3] : 0.0;
  const double p_d0 = c.form == "eq12-diameter-powers" ? p[4] : 0.0;
  return [p, o, p_d, p_d0](const BedRecord& b) {
    return threshold_diameter_powers(p[0], p[1], p[2], p_d, p_d0, b.diameter_m, b.density_kg_m3, b.cohesion_G,
                                     o.rho_f_kg_m3, o.g_m_s2);
  };
}

}  // namespace

FormSelection select_forms(const std::vector<const BedRecord*>& beds, const FitOptions& o, const SelectionRule& rule) {
  FormSelection s;
  s.laws.push_back(select_law(Law::threshold,
                              {threshold_model(o, ThresholdForm::eq12), threshold_model(o, ThresholdForm::cohesion_power),
                               threshold_model(o, ThresholdForm::diameter_power),
                               threshold_model(o, ThresholdForm::diameter_powers), threshold_table_model(beds, o)},
                              "rms of ln(u*t scheme / u*t DEM) per held-out bed record", beds, o, rule));
  const ThresholdOf ut_of = threshold_of(s.laws[0].candidates[s.laws[0].selected], o);
  s.laws.push_back(select_law(Law::rate,
                              {rate_model(RateForm::eq13, ut_of, o.g_m_s2), rate_model(RateForm::ratio_power, ut_of, o.g_m_s2),
                               rate_model(RateForm::threshold_power, ut_of, o.g_m_s2),
                               rate_table_model(beds, ut_of, o.g_m_s2)},
                              "Poisson deviance per held-out rate point above the selected threshold law (steady points where they span two u*)", beds, o,
                              rule));
  s.laws.push_back(select_law(Law::takeoff_speed, {speed_model(o, false), speed_model(o, true)},
                              "negative log-likelihood per held-out take-off (nats)", beds, o, rule));
  s.laws.push_back(select_law(Law::takeoff_angle_alpha, {alpha_model(false), alpha_model(true)},
                              "negative log-likelihood per held-out take-off (nats)", beds, o, rule));
  return s;
}

const FormCandidate& FormSelection::selected(Law l) const {
  for (const LawSelection& ls : laws)
    if (ls.law == l) return ls.candidates[ls.selected];
  throw std::out_of_range("FormSelection: no such law");
}

bool FormSelection::seed_forms_only() const {
  for (const LawSelection& ls : laws)
    if (ls.selected != 0) return false;
  return true;
}

}  // namespace entrain::cal::fit
