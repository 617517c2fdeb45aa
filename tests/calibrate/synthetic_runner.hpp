// TEST-ONLY runner: instead of DEM it draws every case from KNOWN distributions
// (synthetic_model.hpp), deterministically from the case's seeds. It lets the tests drive the
// whole calibration (store, resume, shards, MPI, fits, scheme, report) in milliseconds.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "calibrate/core/execute.hpp"
#include "tests/calibrate/synthetic_model.hpp"

namespace entrain::cal::testing {

class SyntheticTestRunner final : public CaseRunner {
 public:
  SyntheticTestRunner() = default;
  std::string name() const override { return "synthetic-test-only"; }

  // Knobs for the tests: fail one case by id; sleep per case.
  std::string fail_id;
  int sleep_ms = 0;
  std::atomic<int> calls{0};

  CaseResult run(const CaseSpec& c, const Campaign& campaign, const CaseProgressFn& progress) override {
    ++calls;
    if (c.id == fail_id) throw std::runtime_error("synthetic failure requested for " + c.id);
    if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    if (progress) progress("synthetic", 0.5);
    SyntheticTruth t;
    t.material = c.material.name;
    t.density_kg_m3 = c.material.density_kg_m3;
    std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), static_cast<unsigned long>(c.run_seed & 0xffffffffu));
    const bool rel = campaign.u_star.mode == UStarRule::Mode::relative;
    const fit::BedRecord b = synthetic_bed(t, c.diameter_m, c.cohesion_G, c.repeat, campaign.u_star.values, rel, rng.get());
    CaseResult r = result_skeleton(c);
    r.runner = name();
    r.threshold_found = true;
    r.u_star_t_m_s = b.u_star_t_m_s;
    r.bracket_lo_m_s = 0.98 * b.u_star_t_m_s;
    r.bracket_hi_m_s = 1.02 * b.u_star_t_m_s;
    r.t_crit_s = b.t_crit_s;
    r.porosity = 0.4;
    r.h_bed_m = 10 * c.diameter_m;
    r.grains = 1000;
    for (const fit::RatePoint& p : b.rates) {
      RateRecord q;
      q.u_star_m_s = p.u_star_m_s;
      q.rate_per_m2_s = p.rate_per_m2_s;
      q.rate_sigma_per_m2_s = p.rate_sigma_per_m2_s;
      q.count_in_window = static_cast<std::int64_t>(p.takeoffs.size());
      q.window_end_s = 0.05;
      q.steady = true;
      q.t_first_s = b.t_crit_s * b.u_star_t_m_s / p.u_star_m_s;
      double t_s = 0.0;
      for (const fit::Takeoff& o : p.takeoffs) {
        t_s += 0.001;
        q.takeoffs.push_back({o.speed_m_s, o.alpha_rad * 180.0 / M_PI, o.beta_rad * 180.0 / M_PI, t_s});
      }
      r.rates.push_back(std::move(q));
    }
    r.wall_s = 0.001;
    if (progress) progress("done", 1.0);
    return r;
  }
};

}  // namespace entrain::cal::testing
