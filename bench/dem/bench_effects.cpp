// Cost per particle-step of each effect set on a dense, contact-saturated packing (a cubic
// lattice compressed by 0.1%: every grain has 6 contacts, 3 per grain in the half list, close to
// the 2.4 of a deposited bed), and the same with 2 threads. Run:
//   build-dem/bench/dem/entrain_dem_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// items_per_second = particle-steps/s; ns_per_particle_step is the per-effect cost.
#include <benchmark/benchmark.h>

#include <memory>

#include "dem/core/engine.hpp"

using namespace entrain::dem;

namespace {

constexpr double kD = 200e-6;
constexpr int kN = 16;  // 16^3 = 4096 grains

class Breeze : public ExternalForce {  // a uniform drag-like force: the cost of one hook
 public:
  void add_forces(const ForceView& v) override {
    for (std::size_t i = 0; i < v.n; ++i) v.fx[i] += 1e-9 * (0.1 - v.vx[i]);
  }
};

std::unique_ptr<Engine> lattice(const Effects& fx, int threads,
                                PairKernel kernel = PairKernel::automatic) {
  EngineConfig c;
  const double a = 0.999 * kD;
  c.box.lo = {0, 0, 0};
  c.box.hi = {kN * a, kN * a, kN * a + 0.0 * kD};
  c.box.z_lo = c.box.z_hi = Boundary::wall;
  c.effects = fx;
  c.bond_strength_N = 1.0;
  c.threads = threads;
  auto e = std::make_unique<Engine>(c);
  e->set_pair_kernel(kernel);
  for (int k = 0; k < kN; ++k)
    for (int j = 0; j < kN; ++j)
      for (int i = 0; i < kN; ++i)
        e->add_grain({0.5 * kD, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, {}, {}});
  if (fx.bonds) e->form_bonds();
  if (fx.external_forces) e->add_external_force(std::make_shared<Breeze>());
  e->run(10);
  return e;
}

void run_set(benchmark::State& st, Effects fx, int threads,
             PairKernel kernel = PairKernel::automatic) {
  auto e = lattice(fx, threads, kernel);
  st.SetLabel(e->pair_kernel_name());
  for (auto _ : st) e->step();
  const double ps = static_cast<double>(st.iterations()) * static_cast<double>(e->size());
  st.SetItemsProcessed(static_cast<std::int64_t>(ps));
  st.counters["ns_per_particle_step"] =
      benchmark::Counter(ps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["pairs_per_grain"] = static_cast<double>(e->stats().pairs_listed) / e->size();
}

Effects set(bool grav, bool rot, bool fric, bool bonds, bool ext) {
  Effects f;
  f.gravity = grav;
  f.rotation = rot;
  f.friction = fric;
  f.bonds = bonds;
  f.external_forces = ext;
  return f;
}

void BM_normal_only(benchmark::State& s) { run_set(s, set(false, false, false, false, false), 1); }
void BM_friction(benchmark::State& s) { run_set(s, set(false, false, true, false, false), 1); }
void BM_friction_rotation(benchmark::State& s) { run_set(s, set(false, true, true, false, false), 1); }
void BM_friction_rotation_gravity(benchmark::State& s) { run_set(s, set(true, true, true, false, false), 1); }
void BM_all_with_bonds(benchmark::State& s) { run_set(s, set(true, true, true, true, false), 1); }
void BM_all_with_hook(benchmark::State& s) { run_set(s, set(true, true, true, false, true), 1); }
// The reference scalar kernel on the full friction + rotation path, for the speed-up of the
// vectorised pass measured side by side.
void BM_friction_rotation_gravity_scalar(benchmark::State& s) {
  run_set(s, set(true, true, true, false, false), 1, PairKernel::scalar);
}
// The vectorised pass at each instruction set, side by side: which one wins depends on the CPU
// (wide gathers and AVX-512 clocks differ between models).
void BM_friction_rotation_gravity_baseline(benchmark::State& s) {
  run_set(s, set(true, true, true, false, false), 1, PairKernel::baseline);
}
void BM_friction_rotation_gravity_avx2(benchmark::State& s) {
  run_set(s, set(true, true, true, false, false), 1, PairKernel::avx2);
}
void BM_friction_rotation_gravity_2threads(benchmark::State& s) { run_set(s, set(true, true, true, false, false), 2); }

}  // namespace

BENCHMARK(BM_normal_only)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction_rotation)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction_rotation_gravity)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_all_with_bonds)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_all_with_hook)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction_rotation_gravity_scalar)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction_rotation_gravity_baseline)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction_rotation_gravity_avx2)->Unit(benchmark::kMicrosecond)->MinTime(0.5);
BENCHMARK(BM_friction_rotation_gravity_2threads)->Unit(benchmark::kMicrosecond)->MinTime(0.5)->UseRealTime();

BENCHMARK_MAIN();
