// Launch vectors per second: entrain (exact and fast transforms) against a GSL baseline
// (mt19937, gsl_ran_lognormal, gsl_ran_gaussian) in the same binary, over batch sizes.
//   entrain_bench_runtime --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "entrain/entrain.h"

namespace {

struct Fixture {
  entrain_scheme* s = nullptr;
  entrain_material_params p{};
  Fixture() {
    entrain_scheme_load_default(&s, nullptr);
    entrain_scheme_material_params(s, 1, &p, nullptr);
  }
  ~Fixture() { entrain_scheme_free(s); }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

constexpr double kUStar = 0.5, kD = 2e-4;
constexpr int64_t kTotal = 1 << 16;  // events per iteration, so every batch size does the same work

void entrain_launch(benchmark::State& state, int transform) {
  Fixture& f = fixture();
  const size_t batch = size_t(state.range(0));
  std::vector<double> u(kTotal), v(kTotal), w(kTotal);
  entrain_options o;
  entrain_options_init(&o);
  o.transform = transform;
  uint32_t step = 0;
  for (auto _ : state) {
    for (size_t lo = 0; lo < size_t(kTotal); lo += batch) {
      entrain_batch b{batch, 1, lo, 1, 0};
      entrain_sample_launch(f.s, 1, &o, 1, step, &b, {&kUStar, 0, 0}, {&kD, 0, 0},
                            {u.data() + lo, 1, 0}, {v.data() + lo, 1, 0}, {w.data() + lo, 1, 0},
                            nullptr, nullptr);
    }
    ++step;
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kTotal);
  state.counters["ns_per_vector"] = benchmark::Counter(
      double(state.iterations()) * double(kTotal),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_entrain_exact(benchmark::State& s) { entrain_launch(s, ENTRAIN_TRANSFORM_EXACT); }
void BM_entrain_fast(benchmark::State& s) { entrain_launch(s, ENTRAIN_TRANSFORM_FAST); }

// The textbook host loop: GSL mt19937, lognormal speed and alpha, Gaussian beta, same geometry.
void BM_gsl_baseline(benchmark::State& state) {
  Fixture& f = fixture();
  const entrain_material_params& p = f.p;
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 1);
  std::vector<double> u(kTotal), v(kTotal), w(kTotal);
  const double zeta = std::log(p.speed_median_a_m_s + p.speed_median_b * kUStar);
  const double za = std::log(p.alpha_median_rad);
  const double half_pi = 1.5707963267948966;
  for (auto _ : state) {
    for (int64_t i = 0; i < kTotal; ++i) {
      const double V = gsl_ran_lognormal(r, zeta, p.speed_sigma_ln);
      double al = gsl_ran_lognormal(r, za, p.alpha_sigma_ln);
      double be = p.beta_mean_rad + gsl_ran_gaussian(r, p.beta_std_rad);
      al = al > half_pi ? half_pi : al;
      be = be > half_pi ? half_pi : (be < -half_pi ? -half_pi : be);
      const double ca = std::cos(al), sa = std::sin(al), cb = std::cos(be), sb = std::sin(be);
      const double k = V / std::sqrt(cb * cb + ca * ca * sb * sb);
      u[size_t(i)] = ca * cb * k;
      v[size_t(i)] = ca * sb * k;
      w[size_t(i)] = sa * cb * k;
    }
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
  }
  gsl_rng_free(r);
  state.SetItemsProcessed(state.iterations() * kTotal);
  state.counters["ns_per_vector"] = benchmark::Counter(
      double(state.iterations()) * double(kTotal),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_entrain_counts(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<double> c(kTotal);
  const double area = 1e-4, us = 0.5;
  for (auto _ : state) {
    entrain_batch b{size_t(kTotal), 1, 0, 1, 0};
    entrain_sample_counts(f.s, 1, nullptr, 1, 1, &b, {&us, 0, 0}, {&kD, 0, 0}, {nullptr, 0, 0},
                          {&area, 0, 0}, 1e-3, {c.data(), 1, 0}, {nullptr, 0, 0}, nullptr, nullptr);
    benchmark::DoNotOptimize(c.data());
  }
  state.SetItemsProcessed(state.iterations() * kTotal);
  state.counters["ns_per_cell"] = benchmark::Counter(
      double(state.iterations()) * double(kTotal),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_gsl_baseline)->Arg(kTotal)->UseRealTime();
BENCHMARK(BM_entrain_exact)->RangeMultiplier(4)->Range(1, kTotal)->UseRealTime();
BENCHMARK(BM_entrain_fast)->RangeMultiplier(4)->Range(1, kTotal)->UseRealTime();
BENCHMARK(BM_entrain_counts)->UseRealTime();
BENCHMARK_MAIN();
