// entrain_experiment_bench: cost of the drag model and of wind steps, frozen vs not.
// Run: entrain_experiment_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Compare the medians of BM_WindRun/frozen:0 and BM_WindRun/frozen:3 (same bed, same run).
#include <benchmark/benchmark.h>

#include "dem/experiment/entrainment_case.hpp"
#include "dem/fluid/aero.hpp"

using namespace entrain::dem;
using namespace entrain::dem::experiment;

namespace {

CaseSpec bench_case() {
  CaseSpec s;
  s.box_x_d = 16.0;
  s.box_y_d = 8.0;
  s.box_z_d = 24.0;
  s.grain_count = 1400;
  s.insert_height_d = 22.0;
  s.bed_seed = 3;
  return s;
}

const PreparedBed& bench_bed() {
  static const PreparedBed b = prepare_bed(bench_case(), ENTRAIN_EXP_BENCH_CACHE);
  return b;
}

void BM_AeroForce(benchmark::State& st) {
  const auto wind = fluid::WindProfile::log_law(0.5, 200e-6 / 30.0);
  fluid::GrainKinematics g;
  g.radius_m = 1e-4;
  g.mass_kg = 1.11e-8;
  g.density_kg_m3 = 2650.0;
  g.velocity_m_s = {0.1, 0.0, 0.0};
  double z = 1.0e-3, acc = 0.0;
  for (auto _ : st) {
    g.position_m = {0.0, 0.0, z};
    acc += fluid::aero_force(g, 1.0e-3, 1.0e-3, wind, fluid::Air{}, fluid::AeroOptions{}).force_N[0];
    z += 1e-9;
    if (z > 1.1e-3) z = 1.0e-3;
  }
  benchmark::DoNotOptimize(acc);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_AeroForce);

// A 5 ms wind run at 2x this bed's threshold; items = particle-steps integrated.
void BM_WindRun(benchmark::State& st) {
  CaseSpec s = bench_case();
  s.frozen_depth_d = static_cast<double>(st.range(0));
  WindRunOptions o;
  o.duration_s = 0.005;
  double pst = 0.0;
  std::size_t events = 0;
  for (auto _ : st) {
    const WindRun w = run_wind(s, bench_bed(), 0.6, o);
    pst += w.cost.particle_steps;
    events += w.events.size();
  }
  st.counters["particle_steps"] = benchmark::Counter(pst, benchmark::Counter::kAvgIterations);
  st.counters["events"] = benchmark::Counter(static_cast<double>(events),
                                             benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_WindRun)->ArgName("frozen")->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
