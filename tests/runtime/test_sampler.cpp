// Batched stochastic sampling: distributions against analytic CDFs (GSL), Poisson moments,
// bit-identical results across threads and batch splits, strides, bad elements, golden values.
#include <gtest/gtest.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <thread>
#include <vector>

#include "entrain/entrain.h"

namespace {


// Kolmogorov-Smirnov distance of a sample from a CDF.
double ks_distance(std::vector<double> x, const std::function<double(double)>& cdf) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double d = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - double(i) / n, double(i + 1) / n - f});
  }
  return d;
}
// Critical distance at significance 1e-3 (asymptotic Kolmogorov: sqrt(-ln(alpha/2)/2) = 1.949).
double ks_critical(size_t n) { return 1.949 / std::sqrt(double(n)); }

struct Launch {
  std::vector<double> u, v, w;
  size_t bad = 0;
  entrain_status st = ENTRAIN_OK;
};

class Sampler : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(entrain_scheme_load_default(&s_, nullptr), ENTRAIN_OK); }
  void TearDown() override { entrain_scheme_free(s_); }

  // n events with ids id_base.., uniform u* and d unless arrays are given.
  Launch launch(size_t n, const entrain_options& o, double u_star, double d, uint64_t id_base = 0,
                uint32_t seed = 42, uint32_t step = 7, int material = 1) {
    Launch l;
    l.u.assign(n, -1);
    l.v.assign(n, -1);
    l.w.assign(n, -1);
    entrain_batch b{n, 1, id_base, 1, 0};
    entrain_error e{};
    l.st = entrain_sample_launch(s_, material, &o, seed, step, &b, {&u_star, 0, 0}, {&d, 0, 0},
                                 {l.u.data(), 1, 0}, {l.v.data(), 1, 0}, {l.w.data(), 1, 0}, &l.bad, &e);
    return l;
  }
  entrain_scheme* s_ = nullptr;
};

entrain_options opts(int transform = ENTRAIN_TRANSFORM_EXACT, int model = ENTRAIN_LAUNCH_SCHEME) {
  entrain_options o;
  entrain_options_init(&o);
  o.transform = transform;
  o.launch_model = model;
  return o;
}

class Distributions : public Sampler, public ::testing::WithParamInterface<int> {};

TEST_P(Distributions, SpeedAlphaBetaFollowTheSchemeCdfs) {
  const size_t n = 40000;
  const double u_star = 0.5;
  entrain_material_params p{};
  ASSERT_EQ(entrain_scheme_material_params(s_, 1, &p, nullptr), ENTRAIN_OK);
  Launch l = launch(n, opts(GetParam()), u_star, 2e-4);
  ASSERT_EQ(l.st, ENTRAIN_OK);
  std::vector<double> speed(n), alpha(n), beta(n);
  for (size_t i = 0; i < n; ++i) {
    speed[i] = std::sqrt(l.u[i] * l.u[i] + l.v[i] * l.v[i] + l.w[i] * l.w[i]);
    alpha[i] = std::atan2(l.w[i], l.u[i]);  // tan(alpha) = w/u
    beta[i] = std::atan2(l.v[i], l.u[i]);   // tan(beta) = v/u
  }
  const double zeta = std::log(p.speed_median_a_m_s + p.speed_median_b * u_star);
  auto speed_cdf = [&](double x) { return gsl_cdf_lognormal_P(x, zeta, p.speed_sigma_ln); };
  auto alpha_cdf = [&](double x) {
    return gsl_cdf_lognormal_P(x, std::log(p.alpha_median_rad), p.alpha_sigma_ln);
  };
  auto beta_cdf = [&](double x) { return gsl_cdf_gaussian_P(x - p.beta_mean_rad, p.beta_std_rad); };
  const double crit = ks_critical(n);
  EXPECT_LT(ks_distance(speed, speed_cdf), crit);
  EXPECT_LT(ks_distance(alpha, alpha_cdf), crit);
  EXPECT_LT(ks_distance(beta, beta_cdf), crit);
  // Power: the same test rejects a 3 % shift of the speed median and a 5 % wider beta.
  auto shifted = [&](double x) { return gsl_cdf_lognormal_P(x, zeta + 0.03, p.speed_sigma_ln); };
  auto wider = [&](double x) { return gsl_cdf_gaussian_P(x, 1.05 * p.beta_std_rad); };
  EXPECT_GT(ks_distance(speed, shifted), crit);
  EXPECT_GT(ks_distance(beta, wider), crit);
  // The Table 3 mean speed law (the file's own statistic): mean = 0.13 + 0.95 u*.
  double mean = 0;
  for (double x : speed) mean += x / double(n);
  EXPECT_NEAR(mean, 0.13 + 0.95 * u_star, 4.0 * 0.21 * 0.605 / std::sqrt(double(n)));
}

INSTANTIATE_TEST_SUITE_P(Transforms, Distributions,
                         ::testing::Values(int(ENTRAIN_TRANSFORM_EXACT), int(ENTRAIN_TRANSFORM_FAST)),
                         [](const auto& info) { return info.param == 0 ? "exact" : "fast"; });

TEST_F(Sampler, LaunchGeometry) {
  Launch l = launch(1000, opts(), 0.4, 3e-4);
  for (size_t i = 0; i < 1000; ++i) {
    EXPECT_GT(l.u[i], 0.0);  // downwind
    EXPECT_GE(l.w[i], 0.0);  // upward
  }
}

TEST_F(Sampler, ClassicSchemes) {
  const double d = 3e-4, u_star = 0.45;
  Launch ah = launch(64, opts(0, ENTRAIN_LAUNCH_ANDERSON_HAFF), u_star, d);
  ASSERT_EQ(ah.st, ENTRAIN_OK);
  for (size_t i = 0; i < 64; ++i) {
    EXPECT_EQ(ah.u[i], 0.0);
    EXPECT_EQ(ah.v[i], 0.0);
    EXPECT_DOUBLE_EQ(ah.w[i], std::sqrt(2.0 * 9.8 * d));  // vertical at sqrt(2 g d)
  }
  Launch k = launch(64, opts(0, ENTRAIN_LAUNCH_SPEED_3P3_USTAR), u_star, d);
  ASSERT_EQ(k.st, ENTRAIN_OK);
  for (size_t i = 0; i < 64; ++i)
    EXPECT_NEAR(std::sqrt(k.u[i] * k.u[i] + k.v[i] * k.v[i] + k.w[i] * k.w[i]), 3.3 * u_star, 1e-14);
}

TEST_F(Sampler, BitIdenticalAcrossThreadsAndBatchSplits) {
  const size_t n = 60000;
  for (int transform : {0, 1}) {
    const entrain_options o = opts(transform);
    // Varying inputs per event so that every element differs.
    std::vector<double> us(n), d(n);
    for (size_t i = 0; i < n; ++i) {
      us[i] = 0.2 + 1e-5 * double(i);
      d[i] = 2e-4 + 1e-9 * double(i % 1000);
    }
    auto run = [&](size_t lo, size_t hi, std::vector<double>& u, std::vector<double>& v,
                   std::vector<double>& w) {
      entrain_batch b{hi - lo, 1, 1000 + lo, 1, 0};
      entrain_sample_launch(s_, 0, &o, 9, 3, &b, {us.data() + lo, 1, 0}, {d.data() + lo, 1, 0},
                            {u.data() + lo, 1, 0}, {v.data() + lo, 1, 0}, {w.data() + lo, 1, 0},
                            nullptr, nullptr);
    };
    std::vector<double> u1(n), v1(n), w1(n);
    run(0, n, u1, v1, w1);
    for (int threads : {2, 8}) {
      std::vector<double> u(n), v(n), w(n);
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] { run(n * t / threads, n * (t + 1) / threads, u, v, w); });
      for (auto& th : pool) th.join();
      EXPECT_EQ(std::memcmp(u.data(), u1.data(), n * sizeof(double)), 0) << threads;
      EXPECT_EQ(std::memcmp(v.data(), v1.data(), n * sizeof(double)), 0) << threads;
      EXPECT_EQ(std::memcmp(w.data(), w1.data(), n * sizeof(double)), 0) << threads;
    }
    for (size_t chunk : {1, 3, 255, 256, 257, 4099}) {
      std::vector<double> u(n), v(n), w(n);
      for (size_t lo = 0; lo < n; lo += chunk) run(lo, std::min(n, lo + chunk), u, v, w);
      EXPECT_EQ(std::memcmp(u.data(), u1.data(), n * sizeof(double)), 0) << chunk;
      EXPECT_EQ(std::memcmp(w.data(), w1.data(), n * sizeof(double)), 0) << chunk;
    }
  }
}

TEST_F(Sampler, CountsBitIdenticalAcrossThreads) {
  const size_t n = 20000;
  std::vector<double> us(n);
  for (size_t i = 0; i < n; ++i) us[i] = 0.1 + 1e-4 * double(i % 5000);
  const double d = 2e-4, area = 1e-2;
  auto run = [&](size_t lo, size_t hi, std::vector<double>& c) {
    entrain_batch b{hi - lo, 1, lo, 1, 0};
    entrain_sample_counts(s_, 0, nullptr, 5, 11, &b, {us.data() + lo, 1, 0}, {&d, 0, 0},
                          {nullptr, 0, 0}, {&area, 0, 0}, 1e-3, {c.data() + lo, 1, 0},
                          {nullptr, 0, 0}, nullptr, nullptr);
  };
  std::vector<double> c1(n);
  run(0, n, c1);
  double total = 0;
  for (double c : c1) total += c;
  EXPECT_GT(total, 100.0);
  for (int threads : {2, 8}) {
    std::vector<double> c(n);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] { run(n * t / threads, n * (t + 1) / threads, c); });
    for (auto& th : pool) th.join();
    EXPECT_EQ(std::memcmp(c.data(), c1.data(), n * sizeof(double)), 0) << threads;
  }
}

TEST_F(Sampler, FortranTileEqualsTheSameCellsAsAVector) {
  // A 10 x 6 column-major field a(10, 6); the tile a(3:6, 2:4) (1-based) with global ids
  // i + 10 j (0-based) must give the same launch vectors as those cells passed one by one.
  const size_t ld = 10, ncol = 6;
  std::vector<double> field(ld * ncol);
  for (size_t j = 0; j < ncol; ++j)
    for (size_t i = 0; i < ld; ++i) field[i + ld * j] = 0.3 + 0.01 * double(i) + 0.1 * double(j);
  const double d = 2.5e-4;
  std::vector<double> u(ld * ncol, 0), v(ld * ncol, 0), w(ld * ncol, 0);
  const size_t i0 = 2, j0 = 1, n0 = 4, n1 = 3;
  entrain_batch tile{n0, n1, i0 + ld * j0, 1, int64_t(ld)};
  const entrain_options o = opts();
  const ptrdiff_t off = ptrdiff_t(i0 + ld * j0), sld = ptrdiff_t(ld);
  ASSERT_EQ(entrain_sample_launch(s_, 0, &o, 1, 2, &tile, {field.data() + off, 1, sld}, {&d, 0, 0},
                                  {u.data() + off, 1, sld}, {v.data() + off, 1, sld},
                                  {w.data() + off, 1, sld}, nullptr, nullptr),
            ENTRAIN_OK);
  for (size_t j = 0; j < ncol; ++j)
    for (size_t i = 0; i < ld; ++i) {
      const bool in = i >= i0 && i < i0 + n0 && j >= j0 && j < j0 + n1;
      if (!in) {
        EXPECT_EQ(u[i + ld * j], 0.0);  // outside the tile untouched
        continue;
      }
      double uu, vv, ww;
      entrain_batch one{1, 1, i + ld * j, 1, 0};
      ASSERT_EQ(entrain_sample_launch(s_, 0, &o, 1, 2, &one, {&field[i + ld * j], 1, 0}, {&d, 0, 0},
                                      {&uu, 1, 0}, {&vv, 1, 0}, {&ww, 1, 0}, nullptr, nullptr),
                ENTRAIN_OK);
      EXPECT_EQ(uu, u[i + ld * j]);
      EXPECT_EQ(vv, v[i + ld * j]);
      EXPECT_EQ(ww, w[i + ld * j]);
    }
}

TEST_F(Sampler, StreamsDependOnSeedPurposeStepAndId) {
  const entrain_options o = opts();
  Launch a = launch(4, o, 0.5, 2e-4, 0, 1, 1);
  Launch b = launch(4, o, 0.5, 2e-4, 0, 2, 1);  // seed
  Launch c = launch(4, o, 0.5, 2e-4, 0, 1, 2);  // step
  Launch d = launch(4, o, 0.5, 2e-4, 1, 1, 1);  // id shifted by one
  entrain_options op = o;
  op.purpose = 77;
  Launch e = launch(4, op, 0.5, 2e-4, 0, 1, 1);
  EXPECT_NE(a.u[0], b.u[0]);
  EXPECT_NE(a.u[0], c.u[0]);
  EXPECT_NE(a.u[0], e.u[0]);
  EXPECT_EQ(a.u[1], d.u[0]);  // same id, same draws
  EXPECT_EQ(a.u[3], d.u[2]);
}

TEST_F(Sampler, BadElementsAreNaNAndCounted) {
  const size_t n = 6;
  std::vector<double> us = {0.5, NAN, 0.5, -0.1, 0.5, INFINITY};
  std::vector<double> d = {2e-4, 2e-4, -2e-4, 2e-4, 0.0, 2e-4};
  std::vector<double> u(n), v(n), w(n);
  entrain_batch b{n, 1, 0, 1, 0};
  entrain_options o = opts();
  size_t bad = 0;
  entrain_error e{};
  EXPECT_EQ(entrain_sample_launch(s_, 0, &o, 1, 1, &b, {us.data(), 1, 0}, {d.data(), 1, 0},
                                  {u.data(), 1, 0}, {v.data(), 1, 0}, {w.data(), 1, 0}, &bad, &e),
            ENTRAIN_BAD_ELEMENTS);
  EXPECT_EQ(bad, 5u);
  EXPECT_NE(std::string(e.message).find("5 of 6"), std::string::npos) << e.message;
  EXPECT_TRUE(std::isfinite(u[0]));
  for (size_t i = 1; i < n; ++i) EXPECT_TRUE(std::isnan(u[i]) && std::isnan(v[i]) && std::isnan(w[i])) << i;
  // The good element is the same as in a clean batch.
  Launch clean = launch(1, o, 0.5, 2e-4, 0, 1, 1, 0);
  EXPECT_EQ(clean.u[0], u[0]);
  // Checks off: the good element still the same, nothing counted.
  o.check_inputs = 0;
  EXPECT_EQ(entrain_sample_launch(s_, 0, &o, 1, 1, &b, {us.data(), 1, 0}, {d.data(), 1, 0},
                                  {u.data(), 1, 0}, {v.data(), 1, 0}, {w.data(), 1, 0}, &bad, &e),
            ENTRAIN_OK);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(clean.u[0], u[0]);
}

TEST_F(Sampler, BadCellsInCounts) {
  std::vector<double> us = {0.5, NAN, 0.5, 0.5};
  std::vector<double> area = {1e-2, 1e-2, -1.0, 1e-2};
  const double d = 2e-4;
  std::vector<double> c(4), m(4);
  entrain_batch b{4, 1, 0, 1, 0};
  size_t bad = 0;
  EXPECT_EQ(entrain_sample_counts(s_, 0, nullptr, 1, 1, &b, {us.data(), 1, 0}, {&d, 0, 0},
                                  {nullptr, 0, 0}, {area.data(), 1, 0}, 1e-3, {c.data(), 1, 0},
                                  {m.data(), 1, 0}, &bad, nullptr),
            ENTRAIN_BAD_ELEMENTS);
  EXPECT_EQ(bad, 2u);
  EXPECT_TRUE(std::isnan(c[1]) && std::isnan(c[2]) && std::isnan(m[1]));
  EXPECT_TRUE(std::isfinite(c[0]) && std::isfinite(c[3]));
}

// Poisson counts: mean and variance equal lambda, below and above the inversion limit.
class PoissonMoments : public Sampler, public ::testing::WithParamInterface<double> {};

TEST_P(PoissonMoments, MeanAndVarianceEqualLambda) {
  const double lambda = GetParam();
  const size_t n = 200000;
  const double d = 2e-4, u_star = 0.5, dt = 1e-3;
  double rate = 0, ut = 0;
  ASSERT_EQ(entrain_threshold(s_, 0, d, 0, 0, nullptr, &ut, nullptr), ENTRAIN_OK);
  ASSERT_EQ(entrain_rate(s_, 0, d, u_star, ut, &rate, nullptr), ENTRAIN_OK);
  const double area = lambda / (rate * dt);
  std::vector<double> c(n), m(n);
  entrain_batch b{n, 1, 0, 1, 0};
  ASSERT_EQ(entrain_sample_counts(s_, 0, nullptr, 3, 1, &b, {&u_star, 0, 0}, {&d, 0, 0},
                                  {nullptr, 0, 0}, {&area, 0, 0}, dt, {c.data(), 1, 0},
                                  {m.data(), 1, 0}, nullptr, nullptr),
            ENTRAIN_OK);
  EXPECT_NEAR(m[0], lambda, 1e-9 * lambda);
  double mean = 0, var = 0;
  for (double x : c) {
    EXPECT_EQ(x, std::floor(x));
    mean += x;
  }
  mean /= double(n);
  for (double x : c) var += (x - mean) * (x - mean);
  var /= double(n - 1);
  EXPECT_NEAR(mean, lambda, 5.0 * std::sqrt(lambda / double(n)));
  EXPECT_NEAR(var, lambda, 5.0 * std::sqrt((lambda + 2 * lambda * lambda) / double(n)));
  if (lambda < 1.0) {  // P(0) = exp(-lambda)
    const double zeros = double(std::count(c.begin(), c.end(), 0.0)) / double(n);
    EXPECT_NEAR(zeros, std::exp(-lambda), 5.0 * std::sqrt(std::exp(-lambda) / double(n)));
  }
}

INSTANTIATE_TEST_SUITE_P(Lambdas, PoissonMoments, ::testing::Values(0.05, 0.7, 5.0, 40.0, 63.9, 64.0, 300.0, 2.0e4));

TEST_F(Sampler, SuperParticleWeightDividesTheMean) {
  const double d = 2e-4, us = 0.6, area = 0.05;
  double m1 = 0, m10 = 0, c = 0;
  entrain_batch b{1, 1, 0, 1, 0};
  entrain_options o = opts();
  ASSERT_EQ(entrain_sample_counts(s_, 0, &o, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {nullptr, 0, 0},
                                  {&area, 0, 0}, 1e-3, {&c, 1, 0}, {&m1, 1, 0}, nullptr, nullptr),
            ENTRAIN_OK);
  o.super_particle_weight = 10.0;
  ASSERT_EQ(entrain_sample_counts(s_, 0, &o, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {nullptr, 0, 0},
                                  {&area, 0, 0}, 1e-3, {&c, 1, 0}, {&m10, 1, 0}, nullptr, nullptr),
            ENTRAIN_OK);
  EXPECT_DOUBLE_EQ(m10, m1 / 10.0);
  o.super_particle_weight = 0.5;
  entrain_error e{};
  EXPECT_EQ(entrain_sample_counts(s_, 0, &o, 1, 1, &b, {&us, 0, 0}, {&d, 0, 0}, {nullptr, 0, 0},
                                  {&area, 0, 0}, 1e-3, {&c, 1, 0}, {&m10, 1, 0}, nullptr, &e),
            ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("super_particle_weight"), std::string::npos);
}

TEST_F(Sampler, ArgumentErrors) {
  double x = 0.5, out = 0;
  entrain_batch b{1, 1, 0, 1, 0};
  entrain_error e{};
  entrain_options o = opts();
  o.transform = 5;
  EXPECT_EQ(entrain_sample_launch(s_, 0, &o, 1, 1, &b, {&x, 0, 0}, {&x, 0, 0}, {&out, 1, 0},
                                  {&out, 1, 0}, {&out, 1, 0}, nullptr, &e),
            ENTRAIN_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("options.transform"), std::string::npos);
  o = opts();
  EXPECT_EQ(entrain_sample_launch(s_, 0, &o, 1, 1, nullptr, {&x, 0, 0}, {&x, 0, 0}, {&out, 1, 0},
                                  {&out, 1, 0}, {&out, 1, 0}, nullptr, &e),
            ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_EQ(entrain_sample_launch(s_, 0, &o, 1, 1, &b, {&x, 0, 0}, {&x, 0, 0}, {nullptr, 1, 0},
                                  {&out, 1, 0}, {&out, 1, 0}, nullptr, &e),
            ENTRAIN_ERR_NULL_ARGUMENT);
  EXPECT_NE(std::string(e.message).find("u_m_s"), std::string::npos);
  entrain_batch empty{0, 5, 0, 1, 0};
  EXPECT_EQ(entrain_sample_launch(s_, 0, &o, 1, 1, &empty, {&x, 0, 0}, {&x, 0, 0}, {&out, 1, 0},
                                  {&out, 1, 0}, {&out, 1, 0}, nullptr, &e),
            ENTRAIN_OK);
}

// Golden values: the first events of a fixed stream, pinned bit for bit (hex floats). A change
// here means every host's results change: bump the version and say so.
TEST_F(Sampler, GoldenValues) {
  struct Golden {
    int transform;
    double u[3], v[3], w[3];
  };
  const Golden golden[] = {
#include "golden_launch.inc"
  };
  for (const Golden& g : golden) {
    Launch l = launch(3, opts(g.transform), 0.5, 2e-4, 123456789, 2026, 17, 1);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(l.u[size_t(i)], g.u[i]) << g.transform << " " << i;
      EXPECT_EQ(l.v[size_t(i)], g.v[i]) << g.transform << " " << i;
      EXPECT_EQ(l.w[size_t(i)], g.w[i]) << g.transform << " " << i;
    }
  }
  const double counts_golden[] = {
#include "golden_counts.inc"
  };
  std::vector<double> c(8);
  const double us = 0.6, d = 2e-4, area = 2e-5;
  entrain_batch b{8, 1, 99, 1, 0};
  ASSERT_EQ(entrain_sample_counts(s_, 0, nullptr, 2026, 17, &b, {&us, 0, 0}, {&d, 0, 0},
                                  {nullptr, 0, 0}, {&area, 0, 0}, 1e-3, {c.data(), 1, 0},
                                  {nullptr, 0, 0}, nullptr, nullptr),
            ENTRAIN_OK);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(c[size_t(i)], counts_golden[i]) << i;
}

}  // namespace

namespace {

// FNV-1a over the bytes of doubles: pins many outputs in one number.
uint64_t fnv(const std::vector<double>& x, uint64_t h = 1469598103934665603ull) {
  for (double d : x) {
    uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    for (int k = 0; k < 8; ++k) {
      h ^= (b >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  return h;
}

// The fast transform over the sampler's code paths (1-D contiguous, broadcast inputs, strided
// outputs, 2-D tile, bad elements in the middle), which must all give the same bits per id.
TEST_F(Sampler, FastTransformPathsAgreeAndArePinned) {
  const size_t n = 5000;  // not a multiple of any block or vector width
  std::vector<double> us(n), d(n);
  uint64_t x = 12345;
  for (size_t i = 0; i < n; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    us[i] = 0.05 + 2.0 * double(x >> 11) * 0x1p-53;
    d[i] = 5e-5 + 1e-3 * double((x >> 3) & 0xffff) / 65536.0;
  }
  us[5] = NAN;
  us[77] = -1;
  d[99] = 0;
  d[1000] = INFINITY;
  us[2000] = 1e308;  // the speed may overflow: then a non-finite result, NaN and counted
  const entrain_options o = opts(ENTRAIN_TRANSFORM_FAST);
  const uint64_t id0 = 777;
  std::vector<double> u(n), v(n), w(n);
  size_t bad = 0;
  entrain_batch b{n, 1, id0, 1, 0};
  ASSERT_EQ(entrain_sample_launch(s_, 1, &o, 2026, 17, &b, {us.data(), 1, 0}, {d.data(), 1, 0},
                                  {u.data(), 1, 0}, {v.data(), 1, 0}, {w.data(), 1, 0}, &bad, nullptr),
            ENTRAIN_BAD_ELEMENTS);
  for (size_t i : {5, 77, 99, 1000}) EXPECT_TRUE(std::isnan(u[i]) && std::isnan(v[i]) && std::isnan(w[i])) << i;
  EXPECT_EQ(bad, size_t(std::count_if(u.begin(), u.end(), [](double y) { return std::isnan(y); })));
  // Strided outputs and a 2-D tile of the same ids: the same bits.
  std::vector<double> u3(3 * n), v2(2 * n), w1(n);
  ASSERT_EQ(entrain_sample_launch(s_, 1, &o, 2026, 17, &b, {us.data(), 1, 0}, {d.data(), 1, 0},
                                  {u3.data(), 3, 0}, {v2.data(), 2, 0}, {w1.data(), 1, 0}, &bad, nullptr),
            ENTRAIN_BAD_ELEMENTS);
  const size_t n0 = 40, n1 = n / n0;
  std::vector<double> ut(n), vt(n), wt(n);
  entrain_batch tile{n0, n1, id0, 1, int64_t(n0)};
  ASSERT_EQ(entrain_sample_launch(s_, 1, &o, 2026, 17, &tile, {us.data(), 1, n0}, {d.data(), 1, n0},
                                  {ut.data(), 1, n0}, {vt.data(), 1, n0}, {wt.data(), 1, n0}, &bad, nullptr),
            ENTRAIN_BAD_ELEMENTS);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(std::memcmp(&u[i], &u3[3 * i], 8), 0) << i;
    ASSERT_EQ(std::memcmp(&v[i], &v2[2 * i], 8), 0) << i;
    ASSERT_EQ(std::memcmp(&w[i], &w1[i], 8), 0) << i;
    ASSERT_EQ(std::memcmp(&u[i], &ut[i], 8), 0) << i;
    ASSERT_EQ(std::memcmp(&w[i], &wt[i], 8), 0) << i;
  }
  // Broadcast inputs.
  std::vector<double> ub(n), vb(n), wb(n);
  const double u0 = 0.5, d0 = 2e-4;
  ASSERT_EQ(entrain_sample_launch(s_, 1, &o, 2026, 18, &b, {&u0, 0, 0}, {&d0, 0, 0},
                                  {ub.data(), 1, 0}, {vb.data(), 1, 0}, {wb.data(), 1, 0}, &bad, nullptr),
            ENTRAIN_OK);
  // Pinned when the fast variant was defined (see GoldenValues): a change means the variant's
  // outputs changed for some element, which hosts see.
  const uint64_t h = fnv(wb, fnv(vb, fnv(ub, fnv(w, fnv(v, fnv(u))))));
  EXPECT_EQ(h, 0xfcac4c57418a2eb4ull) << std::hex << h;
}

}  // namespace
