#include "calibrate/fit/stats.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace entrain::cal::fit {

void gsl_quiet() {
  static const bool once = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)once;
}

namespace {

void check_weights(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& w, const char* who) {
  if (x.size() != y.size())
    throw std::invalid_argument(std::string(who) + ": x and y differ in length (" +
                                std::to_string(x.size()) + " vs " + std::to_string(y.size()) + ")");
  if (!w.empty() && w.size() != x.size())
    throw std::invalid_argument(std::string(who) + ": weights must be empty or as long as x");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument(std::string(who) + ": non-finite value at index " + std::to_string(i));
    if (!w.empty() && (!std::isfinite(w[i]) || w[i] < 0.0))
      throw std::invalid_argument(std::string(who) + ": weight at index " + std::to_string(i) +
                                  " must be finite and >= 0");
  }
}

}  // namespace

double kolmogorov_q(double lambda) {
  if (!(lambda > 0.0)) return 1.0;
  if (lambda < 0.2) return 1.0;  // series converges slowly; Q is 1 to 1e-20 here
  double sum = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * lambda * lambda);
    sum += (k % 2 == 1 ? term : -term);
    if (term < 1e-16 * std::abs(sum)) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

KsResult ks_test(std::vector<double> x, const std::function<double(double)>& cdf) {
  if (x.empty()) throw std::invalid_argument("ks_test: empty sample");
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double D = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double F = cdf(x[i]);
    D = std::max(D, std::max(F - i / n, (i + 1) / n - F));
  }
  const double sn = std::sqrt(n);
  KsResult r;
  r.D = D;
  r.p_value = kolmogorov_q((sn + 0.12 + 0.11 / sn) * D);  // Stephens (1970)
  return r;
}

double normal_cdf(double x, double mean, double std) {
  gsl_quiet();
  return gsl_cdf_gaussian_P(x - mean, std);
}

double lognormal_cdf(double x, double median, double sigma_ln) {
  gsl_quiet();
  if (x <= 0.0) return 0.0;
  return gsl_cdf_lognormal_P(x, std::log(median), sigma_ln);
}

LognormalFit fit_lognormal(const std::vector<double>& x, bool with_ks) {
  gsl_quiet();
  if (x.size() < 2)
    throw std::invalid_argument("fit_lognormal: need at least 2 samples, got " + std::to_string(x.size()));
  std::vector<double> lx(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !(x[i] > 0.0))
      throw std::invalid_argument("fit_lognormal: sample " + std::to_string(i) +
                                  " must be finite and > 0, got " + std::to_string(x[i]));
    lx[i] = std::log(x[i]);
  }
  const double m = gsl_stats_mean(lx.data(), 1, lx.size());
  const double n = static_cast<double>(lx.size());
  // MLE divisor n (GSL's variance uses n - 1).
  const double s = std::sqrt(gsl_stats_variance_m(lx.data(), 1, lx.size(), m) * (n - 1.0) / n);
  LognormalFit f;
  f.n = x.size();
  f.median = std::exp(m);
  f.sigma_ln = s;
  f.mean = f.median * std::exp(0.5 * s * s);
  f.std = f.mean * std::sqrt(std::expm1(s * s));
  if (!with_ks) {
    f.ks = {0.0, -1.0};
  } else if (s > 0.0) {
    const double med = f.median;
    f.ks = ks_test(x, [med, s](double v) { return lognormal_cdf(v, med, s); });
  } else {
    f.ks = {1.0, 0.0};
  }
  return f;
}

NormalFit fit_normal(const std::vector<double>& x, bool with_ks) {
  gsl_quiet();
  if (x.size() < 2)
    throw std::invalid_argument("fit_normal: need at least 2 samples, got " + std::to_string(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument("fit_normal: sample " + std::to_string(i) + " is not finite");
  const double n = static_cast<double>(x.size());
  NormalFit f;
  f.n = x.size();
  f.mean = gsl_stats_mean(x.data(), 1, x.size());
  f.std = std::sqrt(gsl_stats_variance_m(x.data(), 1, x.size(), f.mean) * (n - 1.0) / n);
  if (!with_ks) {
    f.ks = {0.0, -1.0};
  } else if (f.std > 0.0) {
    const double m = f.mean, s = f.std;
    f.ks = ks_test(x, [m, s](double v) { return normal_cdf(v, m, s); });
  } else {
    f.ks = {1.0, 0.0};
  }
  return f;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& w) {
  gsl_quiet();
  check_weights(x, y, w, "fit_line");
  if (x.size() < 2) throw std::invalid_argument("fit_line: need at least 2 points");
  const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  if (!(*mx > *mn)) throw std::invalid_argument("fit_line: all x are equal; the slope is undetermined");
  LineFit f;
  f.n = x.size();
  int rc = 0;
  if (w.empty())
    rc = gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &f.a, &f.b, &f.cov_aa, &f.cov_ab,
                        &f.cov_bb, &f.chisq);
  else
    rc = gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &f.a, &f.b, &f.cov_aa,
                         &f.cov_ab, &f.cov_bb, &f.chisq);
  if (rc != GSL_SUCCESS) throw std::runtime_error(std::string("fit_line: ") + gsl_strerror(rc));
  return f;
}

double fit_through_origin(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& w) {
  gsl_quiet();
  check_weights(x, y, w, "fit_through_origin");
  if (x.empty()) throw std::invalid_argument("fit_through_origin: need at least 1 point");
  double c = 0.0, cov = 0.0, sumsq = 0.0;
  int rc = 0;
  if (w.empty())
    rc = gsl_fit_mul(x.data(), 1, y.data(), 1, x.size(), &c, &cov, &sumsq);
  else
    rc = gsl_fit_wmul(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c, &cov, &sumsq);
  if (rc != GSL_SUCCESS || !std::isfinite(c))
    throw std::invalid_argument("fit_through_origin: degenerate data (all x zero?)");
  return c;
}

PoissonCount poisson_count(double rate, double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma) || !(rate >= 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("poisson_count: need rate >= 0 and sigma > 0, got rate " + std::to_string(rate) +
                                ", sigma " + std::to_string(sigma));
  if (rate == 0.0) return {0.0, 1.0 / sigma};
  const double exposure = rate / (sigma * sigma);
  return {std::round(rate * exposure), exposure};
}

PoissonLineFit fit_poisson_line(const std::vector<PoissonCount>& c, const std::vector<double>& x) {
  if (c.size() != x.size()) throw std::invalid_argument("fit_poisson_line: counts and x differ in length");
  double count = 0.0, exposure = 0.0;
  for (const auto& p : c) {
    if (!(p.exposure > 0.0) || !std::isfinite(p.exposure) || !(p.count >= 0.0))
      throw std::invalid_argument("fit_poisson_line: every exposure must be finite and > 0, every count >= 0");
    count += p.count;
    exposure += p.exposure;
  }
  const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  if (x.size() < 2 || !(*mx > *mn)) throw std::invalid_argument("fit_poisson_line: need at least 2 distinct x");
  if (!(count > 0.0)) throw std::invalid_argument("fit_poisson_line: no counts");
  auto loglik = [&](double a, double b) {
    double s = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double eta = a + b * x[i];
      s += c[i].count * eta - c[i].exposure * std::exp(eta);
    }
    return s;
  };
  double a = std::log(count / exposure), b = 0.0, ll = loglik(a, b);
  for (int it = 0; it < 200; ++it) {
    double ga = 0.0, gb = 0.0, haa = 0.0, hab = 0.0, hbb = 0.0;  // score and Fisher information
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double mu = c[i].exposure * std::exp(a + b * x[i]);
      ga += c[i].count - mu;
      gb += (c[i].count - mu) * x[i];
      haa += mu;
      hab += mu * x[i];
      hbb += mu * x[i] * x[i];
    }
    const double det = haa * hbb - hab * hab;
    if (!(det > 0.0) || !std::isfinite(det)) break;
    const double da = (hbb * ga - hab * gb) / det, db = (haa * gb - hab * ga) / det;
    double f = 1.0, na = a, nb = b, nll = ll;
    for (int half = 0; half < 60; ++half, f *= 0.5) {
      na = a + f * da;
      nb = b + f * db;
      nll = loglik(na, nb);
      if (nll >= ll) break;
    }
    if (!(nll >= ll)) break;
    const bool done = std::fabs(nb - b) < 1e-12 * std::max(1.0, std::fabs(b)) &&
                      std::fabs(na - a) < 1e-12 * std::max(1.0, std::fabs(a));
    a = na;
    b = nb;
    ll = nll;
    if (done) return {a, b};
  }
  throw std::runtime_error("fit_poisson_line: Newton's method did not converge");
}

Interval percentile_interval(std::vector<double> v, double level) {
  gsl_quiet();
  if (v.empty()) throw std::invalid_argument("percentile_interval: empty bootstrap distribution");
  if (!(level > 0.0 && level <= 1.0))
    throw std::invalid_argument("percentile_interval: level must be in (0, 1], got " + std::to_string(level));
  gsl_sort(v.data(), 1, v.size());
  const double tail = 0.5 * (1.0 - level);
  return {gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), tail),
          gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), 1.0 - tail)};
}

double expanded_level(double level, std::size_t n) {
  gsl_quiet();
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument("expanded_level: level must be in (0, 1), got " + std::to_string(level));
  if (n < 2) return level;
  const double nu = static_cast<double>(n - 1);
  const double t = gsl_cdf_tdist_Qinv(0.5 * (1.0 - level), nu);
  const double tail = gsl_cdf_ugaussian_P(-std::sqrt(static_cast<double>(n) / nu) * t);
  // Very few beds push the level to 1: the interval is then the whole bootstrap range.
  return std::min(1.0, 1.0 - 2.0 * tail);
}

double minimize_1d(const std::function<double(double)>& f, double lo, double hi, bool log_scale, int grid) {
  if (!(lo < hi) || grid < 3 || (log_scale && !(lo > 0.0)))
    throw std::invalid_argument("minimize_1d: needs lo < hi (lo > 0 on a log scale) and grid >= 3");
  const double a = log_scale ? std::log(lo) : lo, b = log_scale ? std::log(hi) : hi;
  auto g = [&](double t) {
    const double v = f(log_scale ? std::exp(t) : t);
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  };
  const double h = (b - a) / (grid - 1);
  int best = 0;
  double fbest = g(a);
  for (int i = 1; i < grid; ++i) {
    const double v = g(a + h * i);
    if (v < fbest) {
      fbest = v;
      best = i;
    }
  }
  double x0 = a + h * std::max(best - 1, 0), x3 = a + h * std::min(best + 1, grid - 1);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = x3 - phi * (x3 - x0), x2 = x0 + phi * (x3 - x0);
  double f1 = g(x1), f2 = g(x2);
  while (x3 - x0 > 1e-10 * std::max(1.0, std::fabs(x0) + std::fabs(x3))) {
    if (f1 < f2) {
      x3 = x2;
      x2 = x1;
      f2 = f1;
      x1 = x3 - phi * (x3 - x0);
      f1 = g(x1);
    } else {
      x0 = x1;
      x1 = x2;
      f1 = f2;
      x2 = x0 + phi * (x3 - x0);
      f2 = g(x2);
    }
  }
  double t = 0.5 * (x0 + x3);
  if (fbest < g(t)) t = a + h * best;  // the grid point, where the bracket's inside is worse
  return log_scale ? std::exp(t) : t;
}

double weibull_log_pdf(double x, double scale, double k) {
  const double z = x / scale;
  return std::log(k / scale) + (k - 1.0) * std::log(z) - std::pow(z, k);
}

double weibull_cdf(double x, double scale, double k) {
  return x <= 0.0 ? 0.0 : -std::expm1(-std::pow(x / scale, k));
}

namespace {

void check_positive_sample(const std::vector<double>& x, const char* who) {
  if (x.size() < 2) throw std::invalid_argument(std::string(who) + ": needs at least 2 values");
  for (double v : x)
    if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(std::string(who) + ": values must be finite and > 0");
}

constexpr double kShapeLo = 0.2, kShapeHi = 50.0;  // src/scheme_ranges.hpp's Weibull shape range

double weibull_log_likelihood(const std::vector<double>& x, double scale, double k) {
  double ll = 0.0;
  for (double v : x) ll += weibull_log_pdf(v, scale, k);
  return ll;
}

void weibull_ks(const std::vector<double>& x, WeibullFit& f) {
  const double sc = f.scale, k = f.shape_k;
  f.ks = ks_test(x, [sc, k](double v) { return weibull_cdf(v, sc, k); });
}

}  // namespace

namespace {

// Newton's method on a concave profile log-likelihood's score in k, from the moment estimate
// k0 = pi / (sqrt(6) std(ln x)), kept in [kShapeLo, kShapeHi]; score_and_slope(k, g, h) gives the
// score g and its derivative h < 0. Falls back to minimize_1d on `nll` when it does not settle.
double weibull_shape(const std::vector<double>& lx, const std::function<void(double, double&, double&)>& score_and_slope,
                     const std::function<double(double)>& nll) {
  double m = 0.0, v = 0.0;
  for (double l : lx) m += l / static_cast<double>(lx.size());
  for (double l : lx) v += (l - m) * (l - m) / static_cast<double>(lx.size());
  double k = v > 0.0 ? std::clamp(1.2825498301618641 / std::sqrt(v), kShapeLo, kShapeHi) : 1.0;
  for (int it = 0; it < 100; ++it) {
    double g = 0.0, h = 0.0;
    score_and_slope(k, g, h);
    if (!(h < 0.0) || !std::isfinite(g)) break;
    const double next = std::clamp(k - g / h, 0.5 * k, 2.0 * k);
    if (std::fabs(next - k) <= 1e-13 * k) return std::clamp(next, kShapeLo, kShapeHi);
    k = std::clamp(next, kShapeLo, kShapeHi);
  }
  return minimize_1d(nll, kShapeLo, kShapeHi, true);
}

std::vector<double> logs_of(const std::vector<double>& x) {
  std::vector<double> l;
  l.reserve(x.size());
  for (double v : x) l.push_back(std::log(v));
  return l;
}

// The fit from the shape's score and the scale at each shape.
WeibullFit weibull_fit_of(const std::vector<double>& x, const std::vector<double>& lx,
                          const std::function<void(double, double&, double&)>& score,
                          const std::function<double(double)>& scale_at, bool with_ks) {
  WeibullFit f;
  f.n = x.size();
  f.shape_k = weibull_shape(lx, score, [&](double k) { return -weibull_log_likelihood(x, scale_at(k), k); });
  f.scale = scale_at(f.shape_k);
  if (with_ks) {  // the estimates alone (bootstrap replicates) need neither
    f.log_likelihood = weibull_log_likelihood(x, f.scale, f.shape_k);
    weibull_ks(x, f);
  }
  return f;
}

}  // namespace

WeibullFit fit_weibull(const std::vector<double>& x, bool with_ks) {
  check_positive_sample(x, "fit_weibull");
  const std::vector<double> lx = logs_of(x);
  const double n = static_cast<double>(x.size());
  double mean_l = 0.0;
  for (double l : lx) mean_l += l / n;
  auto scale_at = [&](double k) {
    double s = 0.0;
    for (double l : lx) s += std::exp(k * l);
    return std::pow(s / n, 1.0 / k);
  };
  // Profile score with scale^k = mean x^k: 1/k + mean ln x - S1/S0, S_j = sum (ln x)^j x^k.
  auto score = [&](double k, double& g, double& h) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (double l : lx) {
      const double e = std::exp(k * (l - mean_l));  // scaled: the ratios are unchanged
      s0 += e;
      s1 += l * e;
      s2 += l * l * e;
    }
    const double r1 = s1 / s0;
    g = 1.0 / k + mean_l - r1;
    h = -1.0 / (k * k) - (s2 / s0 - r1 * r1);
  };
  return weibull_fit_of(x, lx, score, scale_at, with_ks);
}

WeibullFit fit_weibull_unit_median(const std::vector<double>& r, bool with_ks) {
  check_positive_sample(r, "fit_weibull_unit_median");
  const std::vector<double> lr = logs_of(r);
  auto scale_at = [](double k) { return std::pow(std::log(2.0), -1.0 / k); };
  // ln L = n ln k + n ln ln 2 + (k - 1) sum ln r - ln 2 sum r^k.
  const double n = static_cast<double>(r.size());
  double sum_l = 0.0;
  for (double l : lr) sum_l += l;
  auto score = [&](double k, double& g, double& h) {
    double s1 = 0.0, s2 = 0.0;
    for (double l : lr) {
      const double e = std::exp(k * l);
      s1 += l * e;
      s2 += l * l * e;
    }
    g = n / k + sum_l - std::log(2.0) * s1;
    h = -n / (k * k) - std::log(2.0) * s2;
  };
  return weibull_fit_of(r, lr, score, scale_at, with_ks);
}

double aic(double log_likelihood, int k) { return 2.0 * k - 2.0 * log_likelihood; }
double bic(double log_likelihood, int k, std::size_t n) {
  return k * std::log(static_cast<double>(n)) - 2.0 * log_likelihood;
}

}  // namespace entrain::cal::fit
