// Elementary estimators the calibration fits are built from: lognormal and normal maximum
// likelihood, straight-line regression, the one-sample Kolmogorov-Smirnov test and percentile
// intervals. All computations go through GSL; errors are reported as exceptions, never by
// GSL's default abort handler (switched off on first use).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace entrain::cal::fit {

// GSL's default error handler calls abort(); library code must report instead. Every use of GSL
// here calls this first (it switches the handler off once).
void gsl_quiet();

// Goodness of fit of a sample against a fully specified CDF.
struct KsResult {
  double D = 0.0;       // sup |F_n - F|
  double p_value = 1.0; // asymptotic Kolmogorov p-value (Stephens' small-n correction)
};

// Eq. 14 read as printed: mu is the median exp(E[ln x]) and sigma the standard deviation of
// ln x. Mean and std of x itself are given beside them so a caller never has to guess.
struct LognormalFit {
  double median = 0.0;    // exp(mean of ln x)
  double sigma_ln = 0.0;  // MLE standard deviation of ln x (divisor n)
  double mean = 0.0;      // median * exp(sigma_ln^2 / 2)
  double std = 0.0;       // mean * sqrt(exp(sigma_ln^2) - 1)
  std::size_t n = 0;
  KsResult ks;            // against the fitted lognormal (parameters estimated: conservative)
};

struct NormalFit {
  double mean = 0.0;
  double std = 0.0;  // MLE, divisor n
  std::size_t n = 0;
  KsResult ks;
};

struct LineFit {
  double a = 0.0;  // intercept
  double b = 0.0;  // slope
  double cov_aa = 0.0, cov_ab = 0.0, cov_bb = 0.0;
  double chisq = 0.0;
  std::size_t n = 0;
};

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

// Throws std::invalid_argument if fewer than 2 values, or any value is not finite and > 0.
// with_ks = false skips the goodness-of-fit sort (bootstrap replicates need the estimates only).
LognormalFit fit_lognormal(const std::vector<double>& x, bool with_ks = true);
// Throws std::invalid_argument if fewer than 2 values or any value is not finite.
NormalFit fit_normal(const std::vector<double>& x, bool with_ks = true);

// Least squares y = a + b x, weights w (empty: all 1). Needs >= 2 distinct x.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& w = {});
// Least squares y = c x through the origin, weights w (empty: all 1). Returns c.
double fit_through_origin(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& w = {});

// Kolmogorov survival function Q(lambda) = 2 sum_{k>=1} (-1)^{k-1} exp(-2 k^2 lambda^2).
double kolmogorov_q(double lambda);
KsResult ks_test(std::vector<double> x, const std::function<double(double)>& cdf);

double normal_cdf(double x, double mean, double std);
double lognormal_cdf(double x, double median, double sigma_ln);

// Percentile interval of a bootstrap distribution at the given two-sided level (e.g. 0.95;
// 1 gives [min, max]). Throws std::invalid_argument if v is empty or level is outside (0, 1].
Interval percentile_interval(std::vector<double> v, double level);

// Hesterberg's expanded percentile level for a bootstrap over n independent units (here beds):
// the plain percentile interval is too narrow for small n (it lacks the n/(n-1) variance factor
// and the Student-t tail), so the tail probability is taken as Phi(-sqrt(n/(n-1)) t_{n-1}).
// Returns the two-sided level (at most 1) to pass to percentile_interval; n < 2 returns `level`.
double expanded_level(double level, std::size_t n);

// Minimum of f on [lo, hi] (lo < hi, f finite somewhere): a scan of `grid` equally spaced points
// (in ln x when log_scale, which needs lo > 0), then golden-section search in the bracket of the
// best grid point to a relative width 1e-10. Returns the abscissa.
double minimize_1d(const std::function<double(double)>& f, double lo, double hi, bool log_scale = false,
                   int grid = 64);

// Weibull with scale lambda and shape k: f(x) = (k/lambda) (x/lambda)^(k-1) exp(-(x/lambda)^k).
double weibull_log_pdf(double x, double scale, double shape_k);
double weibull_cdf(double x, double scale, double shape_k);

struct WeibullFit {
  double scale = 0.0;
  double shape_k = 0.0;
  double log_likelihood = 0.0;  // with_ks only (0 otherwise)
  std::size_t n = 0;
  KsResult ks;  // against the fitted Weibull (parameters estimated: conservative)
};
// Maximum likelihood (shape by profile likelihood: scale^k = mean of x^k at each k), shape in
// [0.2, 50]. Throws std::invalid_argument for fewer than 2 values or any value not finite and > 0.
WeibullFit fit_weibull(const std::vector<double>& x, bool with_ks = true);
// The shape k of a Weibull whose median is fixed at 1 (scale (ln 2)^(-1/k)), by maximum likelihood
// on ratios r = x / median(x); same checks as fit_weibull.
WeibullFit fit_weibull_unit_median(const std::vector<double>& r, bool with_ks = true);

// A rate measured as count / exposure (area x window), recovered from the rate and its counting
// sigma: sigma = sqrt(count) / exposure, and a zero count states sigma = 1 / exposure
// (dem/experiment/rate_measurement.cpp). Throws std::invalid_argument unless sigma > 0 and
// rate >= 0.
struct PoissonCount {
  double count = 0.0;
  double exposure = 0.0;
};
PoissonCount poisson_count(double rate, double sigma);

// Poisson regression with a log link and one regressor: count_i ~ Poisson(exposure_i exp(a + b x_i)),
// by Newton's method on its concave log-likelihood (step halving). The rate it describes is
// exp(a + b x). Throws std::invalid_argument for fewer than 2 distinct x, no counts, or a
// non-finite or non-positive exposure; std::runtime_error when Newton's method does not converge.
struct PoissonLineFit {
  double a = 0.0;  // ln of the rate at x = 0
  double b = 0.0;  // d ln(rate) / dx
};
PoissonLineFit fit_poisson_line(const std::vector<PoissonCount>& c, const std::vector<double>& x);

// Akaike and Bayesian information criteria of a maximised log-likelihood with k parameters on n
// data: AIC = 2k - 2 ln L, BIC = k ln n - 2 ln L.
double aic(double log_likelihood, int k);
double bic(double log_likelihood, int k, std::size_t n);

}  // namespace entrain::cal::fit
