// Cost of the fitting step (calibrate/fit/) against the DEM cases it follows: the fit of a
// Table 2 sized campaign with 1000 bootstrap replicates must stay negligible next to the DEM
// (docs/perf/calibrate.md). Synthetic records drawn from known distributions.
#include <benchmark/benchmark.h>

#include <memory>

#include "calibrate/fit/scheme_fit.hpp"
#include "tests/calibrate/synthetic_model.hpp"

namespace {

std::vector<entrain::cal::fit::BedRecord> campaign(int diameters, int cohesions, int repeats, int takeoffs) {
  entrain::cal::testing::SyntheticTruth t;
  t.takeoffs_per_rate = static_cast<std::size_t>(takeoffs);
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(rng.get(), 1);
  std::vector<entrain::cal::fit::BedRecord> beds;
  for (int i = 0; i < diameters; ++i)
    for (int r = 0; r < repeats; ++r)
      for (int c = 0; c < cohesions; ++c) {
        auto b = entrain::cal::testing::synthetic_bed(t, (200 + 100 * i) * 1e-6, 10.0 * c, r, {1.25, 1.6, 2.0}, true, rng.get());
        b.bed_key = std::to_string(i) + "-" + std::to_string(r);
        beds.push_back(std::move(b));
      }
  return beds;
}

// args: replicates; one material of Table 2 (4 d x 3 cohesions x 5 repeats, 50 take-offs per u*).
void BM_FitTable2Material(benchmark::State& state) {
  const auto beds = campaign(4, 3, 5, 50);
  entrain::cal::fit::FitOptions o;
  o.bootstrap_replicates = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(entrain::cal::fit::fit_scheme(beds, o));
  state.counters["beds"] = static_cast<double>(beds.size());
}
BENCHMARK(BM_FitTable2Material)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_LognormalFitWithKs(benchmark::State& state) {
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  std::vector<double> x(static_cast<std::size_t>(state.range(0)));
  for (double& v : x) v = gsl_ran_lognormal(rng.get(), 0.0, 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(entrain::cal::fit::fit_lognormal(x));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_LognormalFitWithKs)->Arg(1000)->Arg(100000);

}  // namespace

BENCHMARK_MAIN();
