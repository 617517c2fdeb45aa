// Distribution error against cost for the runtime's transform variants: for each
// variant and sample size, the Kolmogorov-Smirnov distance of speed, alpha and beta from the
// analytic CDFs (GSL) and the CPU time per launch vector, median of 5 repeats in this one run.
//   entrain_runtime_variants [max_n]   -> CSV on stdout, progress on stderr
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "entrain/entrain.h"

namespace {

// KS distance; samples at or above `atom` (alpha clamped to 90 deg) form a point mass whose
// size is compared with 1 - F(atom) instead of being treated as continuous.
double ks(std::vector<double>& x, double (*cdf)(double, const entrain_material_params&, double),
          const entrain_material_params& p, double u_star, double atom = HUGE_VAL) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double d = 0;
  size_t i = 0;
  for (; i < x.size() && x[i] < atom; ++i) {
    const double f = cdf(x[i], p, u_star);
    d = std::max({d, f - double(i) / n, double(i + 1) / n - f});
  }
  if (i < x.size()) d = std::max(d, std::fabs(double(i) / n - cdf(atom, p, u_star)));
  return d;
}
double speed_cdf(double x, const entrain_material_params& p, double us) {
  return gsl_cdf_lognormal_P(x, std::log(p.speed_median_a_m_s + p.speed_median_b * us), p.speed_sigma_ln);
}
double alpha_cdf(double x, const entrain_material_params& p, double) {
  return gsl_cdf_lognormal_P(x, std::log(p.alpha_median_rad), p.alpha_sigma_ln);
}
double beta_cdf(double x, const entrain_material_params& p, double) {
  return gsl_cdf_gaussian_P(x - p.beta_mean_rad, p.beta_std_rad);
}

}  // namespace

int main(int argc, char** argv) {
  const long max_n = argc > 1 ? std::atol(argv[1]) : 10000000L;
  if (max_n < 1000) {
    std::fprintf(stderr, "usage: %s [max_n >= 1000]\n", argv[0]);
    return 2;
  }
  entrain_scheme* s = nullptr;
  entrain_error e{};
  if (entrain_scheme_load_default(&s, &e)) {
    std::fprintf(stderr, "%s\n", e.message);
    return 1;
  }
  entrain_material_params p{};
  entrain_scheme_material_params(s, 1, &p, nullptr);
  const double us = 0.5, d = 2e-4;
  std::printf("variant,n,ks_speed,ks_alpha,ks_beta,ks_expected_noise,ns_per_vector\n");
  const char* names[2] = {"exact", "fast"};
  for (long n = 1000; n <= max_n; n *= 10) {
    for (int t = 0; t < 2; ++t) {
      const size_t nn = static_cast<size_t>(n);
      std::vector<double> u(nn), v(nn), w(nn);
      entrain_options o;
      entrain_options_init(&o);
      o.transform = t;
      std::vector<double> times;
      for (int rep = 0; rep < 5; ++rep) {  // same draws every repeat; median time
        timespec t0{}, t1{};  // CPU time of this thread: robust to other jobs on the machine
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
        for (long lo = 0; lo < n; lo += 65536) {
          const long m = std::min(65536L, n - lo);
          entrain_batch b{size_t(m), 1, uint64_t(lo), 1, 0};
          entrain_sample_launch(s, 1, &o, 3, 0, &b, {&us, 0, 0}, {&d, 0, 0}, {u.data() + lo, 1, 0},
                                {v.data() + lo, 1, 0}, {w.data() + lo, 1, 0}, nullptr, nullptr);
        }
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
        times.push_back((double(t1.tv_sec - t0.tv_sec) * 1e9 + double(t1.tv_nsec - t0.tv_nsec)) / double(n));
      }
      std::sort(times.begin(), times.end());
      std::vector<double> sp(nn), al(nn), be;
      be.reserve(nn);
      for (size_t i = 0; i < size_t(n); ++i) {
        sp[i] = std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]);
        al[i] = std::atan2(w[i], u[i]);
        // beta = atan(v/u) is undefined for a vertical launch (u = 0, alpha clamped to 90 deg).
        if (u[i] > 1e-12 * sp[i]) be.push_back(std::atan2(v[i], u[i]));
      }
      const double ds = ks(sp, speed_cdf, p, us);
      const double da = ks(al, alpha_cdf, p, us, 0.5 * 3.14159265358979323846 * (1.0 - 1e-15));
      const double db = ks(be, beta_cdf, p, us);
      // E[D] for a correct sampler: sqrt(pi/2) ln 2 / sqrt(n) = 0.8687 / sqrt(n).
      std::printf("%s,%ld,%.3e,%.3e,%.3e,%.3e,%.3f\n", names[t], n, ds, da, db, 0.8687 / std::sqrt(double(n)), times[2]);
      std::fflush(stdout);
      std::fprintf(stderr, "variants: %s n=%ld done\n", names[t], n);
    }
  }
  entrain_scheme_free(s);
  return 0;
}
