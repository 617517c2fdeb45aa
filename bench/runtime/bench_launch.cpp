// Launch vectors per second: entrain (exact and fast transforms) against a GSL baseline
// (mt19937, gsl_ran_lognormal, gsl_ran_gaussian) in the same binary, over batch sizes.
//   entrain_bench_runtime --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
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

// kTotal launch vectors per iteration from material m of scheme s, in batches of `batch`.
void launch_loop(benchmark::State& state, const entrain_scheme* s, int m, int transform, size_t batch) {
  std::vector<double> u(kTotal), v(kTotal), w(kTotal);
  entrain_options o;
  entrain_options_init(&o);
  o.transform = transform;
  uint32_t step = 0;
  for (auto _ : state) {
    for (size_t lo = 0; lo < size_t(kTotal); lo += batch) {
      entrain_batch b{batch, 1, lo, 1, 0};
      entrain_sample_launch(s, m, &o, 1, step, &b, {&kUStar, 0, 0}, {&kD, 0, 0},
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

void entrain_launch(benchmark::State& state, int transform) {
  launch_loop(state, fixture().s, 1, transform, size_t(state.range(0)));
}

// Version 2 shapes against today's lognormal form, on one scheme whose materials differ only
// in the shapes (same location line, beta and constants), at batches of 4096.
const char* kFormsScheme = R"({"format": "entrain-scheme", "version": 2, "name": "bench-forms",
  "provenance": {"producer": "bench_launch", "date": "2000-01-01"}, "materials": {)";
std::string forms_material(const char* name, bool weibull_speed, bool weibull_alpha,
                           const std::string& rate = R"({"form": "shao-2008-eq13", "xi": 0.01})",
                           const std::string& extra = "",
                           const std::string& threshold = R"({"form": "jia-wang-eq12", "A_N": {"form": "sqrt", "value": 0.111}})") {
  std::string m = std::string("\"") + name + R"(": {
    "constants": {"particle_density_kg_m3": 2650.0, "air_density_kg_m3": 1.225, "gravity_m_s2": 9.8,
                  "air_kinematic_viscosity_m2_s": 1.5e-5},
    "threshold": )" + threshold + R"(,
    "cohesion": {"rule": "F_phi_over_d", "default_F_phi_over_weight": 0.0},
    "rate": )" + rate + R"(,
    "takeoff_speed": {"distribution": ")";
  m += weibull_speed ? R"(weibull", "location": {"statistic": "median", "a_m_s": 0.1, "b": 0.25},
                         "spread": {"rule": "constant_shape", "shape_k": 3.5}},)"
                     : R"(lognormal", "location": {"statistic": "median", "a_m_s": 0.1, "b": 0.25},
                         "spread": {"rule": "constant_sigma_ln", "sigma_ln": 0.26}},)";
  m += weibull_alpha ? R"("takeoff_angle_alpha": {"distribution": "weibull", "parameterization": "scale_shape",
                           "scale_deg": 15.0, "shape_k": 1.4},)"
                     : R"("takeoff_angle_alpha": {"distribution": "lognormal", "parameterization": "median_sigma_ln",
                           "median_deg": 12.0, "sigma_ln": 0.8},)";
  m += R"("lateral_angle_beta": {"distribution": "normal", "mean_deg": 0.0, "std_deg": 7.0})" + extra + "}";
  return m;
}
struct FormsFixture {
  entrain_scheme* s = nullptr;
  FormsFixture() {
    const std::string text = std::string(kFormsScheme) + forms_material("a-lognormal", false, false) + "," +
                             forms_material("b-weibull-speed", true, false) + "," +
                             forms_material("c-weibull-alpha", false, true) + "," +
                             forms_material("d-weibull-both", true, true) + "}}";
    entrain_error e{};
    if (entrain_scheme_load_buffer(text.data(), text.size(), &s, &e) != ENTRAIN_OK) std::abort();
  }
  ~FormsFixture() { entrain_scheme_free(s); }
};

// One material of the forms scheme (0 lognormal, 1 Weibull speed, 2 Weibull alpha, 3 both).
void forms_launch(benchmark::State& state, int transform) {
  static FormsFixture f;
  launch_loop(state, f.s, int(state.range(0)), transform, 4096);
}
void BM_forms_exact(benchmark::State& s) { forms_launch(s, ENTRAIN_TRANSFORM_EXACT); }
void BM_forms_fast(benchmark::State& s) { forms_launch(s, ENTRAIN_TRANSFORM_FAST); }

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

// The count kernel by rate form, on one scheme whose materials differ only in the rate law:
// 0 Eq. 13, 1 eq13-ratio-power, 2 eq13-threshold-power, 3 power-table (two diameters, two
// levels each, the kernel interpolating between them).
struct RateFormsFixture {
  entrain_scheme* s = nullptr;
  RateFormsFixture() {
    const std::string table = R"({"form": "power-table", "nodes": [
      {"d_m": 1.5e-4, "threshold_over_sqrt_gd": 3, "rate_at_threshold_per_m2_s": 2e6, "exponent": 4.5},
      {"d_m": 1.5e-4, "threshold_over_sqrt_gd": 30, "rate_at_threshold_per_m2_s": 6e9, "exponent": 0.9},
      {"d_m": 3e-4, "threshold_over_sqrt_gd": 3, "rate_at_threshold_per_m2_s": 6e5, "exponent": 4.4},
      {"d_m": 3e-4, "threshold_over_sqrt_gd": 30, "rate_at_threshold_per_m2_s": 2e9, "exponent": 1.0}]})";
    const std::string text =
        std::string(kFormsScheme) + forms_material("a-eq13", false, false) + "," +
        forms_material("b-ratio-power", false, false, R"({"form": "eq13-ratio-power", "xi": 0.01, "m": -1.2})") + "," +
        forms_material("c-threshold-power", false, false,
                       R"({"form": "eq13-threshold-power", "xi": 0.001, "m": -1.2, "q": 0.6})") +
        "," + forms_material("d-power-table", false, false, table) + "}}";
    entrain_error e{};
    if (entrain_scheme_load_buffer(text.data(), text.size(), &s, &e) != ENTRAIN_OK) std::abort();
  }
  ~RateFormsFixture() { entrain_scheme_free(s); }
};

// kTotal cells of one count call (u* 0.5 m/s, d 200 um, the scheme's own threshold).
void counts_loop(benchmark::State& state, const entrain_scheme* s, int m) {
  std::vector<double> c(kTotal);
  const double area = 1e-4, us = 0.5;
  for (auto _ : state) {
    entrain_batch b{size_t(kTotal), 1, 0, 1, 0};
    entrain_sample_counts(s, m, nullptr, 1, 1, &b, {&us, 0, 0}, {&kD, 0, 0}, {nullptr, 0, 0},
                          {&area, 0, 0}, 1e-3, {c.data(), 1, 0}, {nullptr, 0, 0}, nullptr, nullptr);
    benchmark::DoNotOptimize(c.data());
  }
  state.SetItemsProcessed(state.iterations() * kTotal);
  state.counters["ns_per_cell"] = benchmark::Counter(
      double(state.iterations()) * double(kTotal),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_counts_rate_forms(benchmark::State& state) {
  static RateFormsFixture f;
  counts_loop(state, f.s, int(state.range(0)));
}

void BM_entrain_counts(benchmark::State& state) { counts_loop(state, fixture().s, 1); }

// The threshold by form, on one scheme whose materials differ only in the threshold law: 0 Eq.
// 12, 1 eq12-diameter-powers, 2 threshold-table (4 diameters x 4 bonds, the kernel interpolating
// between them). kTotal scalar calls per iteration over a sweep of d 150-650 um and F_phi 0-50 G.
struct ThresholdFormsFixture {
  entrain_scheme* s = nullptr;
  ThresholdFormsFixture() {
    std::string nodes;
    const double d_um[] = {200, 300, 400, 600}, f_G[] = {0, 2, 10, 50};
    for (double d : d_um)
      for (double f : f_G)
        nodes += std::string(nodes.empty() ? "" : ",") + R"({"d_m": )" + std::to_string(d * 1e-6) +
                 R"(, "F_phi_over_weight": )" + std::to_string(f) + R"(, "u_star_t_m_s": )" +
                 std::to_string(0.2 * std::sqrt(d / 200.0) * (1.0 + 0.1 * f)) + "}";
    const std::string rate = R"({"form": "shao-2008-eq13", "xi": 0.01})";
    const std::string text =
        std::string(kFormsScheme) + forms_material("a-eq12", false, false) + "," +
        forms_material("b-diameter-powers", false, false, rate, "",
                       R"({"form": "eq12-diameter-powers", "A_N": {"form": "sqrt", "value": 0.34}, "c_phi": 1.39,
                           "n_phi": 1.28, "p_d": 0.34, "p_d0": 0.35})") +
        "," + forms_material("c-threshold-table", false, false, rate, "", R"({"form": "threshold-table", "nodes": [)" + nodes + "]}") +
        "}}";
    entrain_error e{};
    if (entrain_scheme_load_buffer(text.data(), text.size(), &s, &e) != ENTRAIN_OK) std::abort();
  }
  ~ThresholdFormsFixture() { entrain_scheme_free(s); }
};

void BM_threshold_forms(benchmark::State& state) {
  static ThresholdFormsFixture f;
  const int m = int(state.range(0));
  std::vector<double> d(kTotal), F(kTotal);
  for (int64_t i = 0; i < kTotal; ++i) {
    d[size_t(i)] = 1.5e-4 + 5e-4 * double(i % 251) / 250.0;
    F[size_t(i)] = 50.0 * double(i % 97) / 96.0;
  }
  double sum = 0.0;
  for (auto _ : state) {
    for (int64_t i = 0; i < kTotal; ++i) {
      double ut = 0.0;
      entrain_threshold(f.s, m, d[size_t(i)], ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, F[size_t(i)], nullptr, &ut, nullptr);
      sum += ut;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kTotal);
  state.counters["ns_per_call"] = benchmark::Counter(
      double(state.iterations()) * double(kTotal),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The domain policies (range(0): 1 extrapolate, 2 clamp, 3 refuse) on a material whose domain
// holds every element of the loops above (u* = 0.5 m/s, d = 200 um, u*/u*t about 2.2): the cost
// of placing each element, nothing moved or refused. Launches in batches of 4096.
struct DomainFixture {
  entrain_scheme* s = nullptr;
  DomainFixture() {
    const std::string domain = R"(, "domain": {"diameter_m": {"min": 1e-4, "max": 6e-4},
      "F_phi_over_weight": {"min": 0, "max": 50}, "u_star_over_threshold": {"min": 1.25, "max": 10},
      "u_star_m_s": {"min": 0.1, "max": 20}})";
    const std::string text = std::string(kFormsScheme) +
                             forms_material("a-lognormal", false, false, R"({"form": "shao-2008-eq13", "xi": 0.01})", domain) +
                             "}}";
    entrain_error e{};
    if (entrain_scheme_load_buffer(text.data(), text.size(), &s, &e) != ENTRAIN_OK) std::abort();
  }
  ~DomainFixture() { entrain_scheme_free(s); }
};
DomainFixture& domain_fixture() {
  static DomainFixture f;
  return f;
}
void BM_domain_launch(benchmark::State& state, int transform) {
  entrain_scheme_set_domain_policy(domain_fixture().s, int(state.range(0)), nullptr);
  launch_loop(state, domain_fixture().s, 0, transform, 4096);
}
void BM_domain_launch_exact(benchmark::State& s) { BM_domain_launch(s, ENTRAIN_TRANSFORM_EXACT); }
void BM_domain_launch_fast(benchmark::State& s) { BM_domain_launch(s, ENTRAIN_TRANSFORM_FAST); }
void BM_domain_counts(benchmark::State& state) {
  entrain_scheme_set_domain_policy(domain_fixture().s, int(state.range(0)), nullptr);
  counts_loop(state, domain_fixture().s, 0);
}

}  // namespace

BENCHMARK(BM_gsl_baseline)->Arg(kTotal)->UseRealTime();
BENCHMARK(BM_entrain_exact)->RangeMultiplier(4)->Range(1, kTotal)->UseRealTime();
BENCHMARK(BM_entrain_fast)->RangeMultiplier(4)->Range(1, kTotal)->UseRealTime();
BENCHMARK(BM_entrain_counts)->UseRealTime();
BENCHMARK(BM_counts_rate_forms)->DenseRange(0, 3)->UseRealTime();
BENCHMARK(BM_threshold_forms)->DenseRange(0, 2)->UseRealTime();
BENCHMARK(BM_forms_exact)->DenseRange(0, 3)->UseRealTime();
BENCHMARK(BM_forms_fast)->DenseRange(0, 3)->UseRealTime();
BENCHMARK(BM_domain_launch_exact)->DenseRange(1, 3)->UseRealTime();
BENCHMARK(BM_domain_launch_fast)->DenseRange(1, 3)->UseRealTime();
BENCHMARK(BM_domain_counts)->DenseRange(1, 3)->UseRealTime();
BENCHMARK_MAIN();
