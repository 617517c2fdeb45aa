#include "dem/experiment/threshold_search.hpp"

#include <algorithm>
#include <string>

#include "common/range.hpp"
#include "dem/core/error.hpp"
#include "dem/experiment/case_ranges.hpp"
#include "dem/experiment/threshold_guess.hpp"

namespace entrain::dem::experiment {

namespace {

// Runs the probes of one search: each a wind run at one u* that ends at the first take-off.
class Prober {
 public:
  Prober(const CaseSpec& s, const PreparedBed& bed, const ThresholdSearch& q,
         const ProgressFn& progress, ThresholdResult& r)
      : spec_(s), bed_(bed), progress_(progress), r_(r) {
    spec_.trajectory_sample = 0;
    // The window counts from the ramp's end; a take-off during the ramp entrains too (the wind
    // it came at is below u*). A bed at rest under a rising wind may move again, so the rest
    // that ends a probe is looked for only once the ramp is over and the wind is steady.
    opt_.duration_s = s.wind_ramp_s + threshold_window_length_s(s);
    opt_.stop_at_first_takeoff = true;
    opt_.record_launch = false;  // a probe keeps the first take-off's time only
    opt_.stop_at_rest = q.stop_at_rest;
  }

  ThresholdProbe operator()(double u) {
    ProgressFn inner;
    if (progress_) {
      const int k = static_cast<int>(r_.probes.size());
      inner = [this, k](const Progress& pr) {
        progress_({"threshold probe " + std::to_string(k + 1) + " " + pr.stage, pr.done, pr.total});
      };
    }
    const WindRun w = run_wind(spec_, bed_, u, opt_, inner);
    r_.cost.steps += w.cost.steps;
    r_.cost.particle_steps += w.cost.particle_steps;
    r_.cost.wall_s += w.cost.wall_s;
    ThresholdProbe pr{u, w.first_takeoff_s >= 0.0, w.first_takeoff_s, w.ended_at_rest,
                      w.duration_s, w.first_broken_bond};
    r_.probes.push_back(pr);
    return pr;
  }
  int count() const { return static_cast<int>(r_.probes.size()); }

 private:
  CaseSpec spec_;
  const PreparedBed& bed_;
  const ProgressFn& progress_;
  WindRunOptions opt_;
  ThresholdResult& r_;
};

// The bracket [lo, hi] of the search, and the first take-off time at hi.
struct Bracket {
  double lo = -1.0, hi = -1.0, t_hi = -1.0;
  void take(const ThresholdProbe& p) {
    if (p.entrained) {
      hi = p.u_star_m_s;
      t_hi = p.first_takeoff_s;
    } else {
      lo = p.u_star_m_s;
    }
  }
};

// Bracketing factors: initial_growth, squared after each probe, capped at growth.
class Growth {
 public:
  explicit Growth(const ThresholdSearch& q)
      : g_(q.initial_growth > 0.0 ? q.initial_growth : q.growth), max_(q.growth) {}
  double next() {
    const double f = g_;
    g_ = std::min(max_, g_ * g_);
    return f;
  }

 private:
  double g_, max_;
};

// From a first probe, steps down (it entrained) or up (it did not) until both ends are known.
Bracket bracket(const CaseSpec& s, const ThresholdSearch& q, double u, Prober& probe) {
  Bracket b;
  Growth growth(q);
  b.take(probe(u));
  while (b.lo < 0.0) {
    if (probe.count() >= q.max_probes)
      throw RuntimeError("threshold: no u* without take-off found down to " + std::to_string(b.hi));
    b.take(probe(b.hi / growth.next()));
  }
  while (b.hi < 0.0) {
    if (probe.count() >= q.max_probes)
      throw RuntimeError("threshold: no take-off within " + std::to_string(threshold_window_length_s(s)) +
                         " s up to u* = " + std::to_string(b.lo) + " m/s");
    b.take(probe(b.lo * growth.next()));
  }
  return b;
}

}  // namespace

void validate_threshold_search(const ThresholdSearch& q) {
  using common::check_range;
  try {
    check_range("threshold.growth", q.growth, ranges::kGrowth);
    check_range("threshold.relative_tolerance", q.relative_tolerance, ranges::kRelativeTolerance);
    check_range("threshold.max_probes", q.max_probes, ranges::kMaxProbes);
    check_range("threshold.u_star_guess_m_s", q.u_star_guess_m_s, ranges::kUStar_m_s, "m/s");
    if (q.initial_growth != 0.0)
      check_range("threshold.initial_growth", q.initial_growth,
                  common::Range{1.0, q.growth, false, true}, "(or 0: growth from the start)");
  } catch (const common::FieldError& e) {
    throw ConfigError(e.what());
  }
}

ThresholdResult find_threshold(const CaseSpec& s, const PreparedBed& bed,
                               const ThresholdSearch& q, const ProgressFn& progress) {
  validate_case_spec(s);
  validate_threshold_search(q);
  ThresholdResult r;
  r.window_s = threshold_window_length_s(s);
  Prober probe(s, bed, q, progress, r);
  const double guess = q.u_star_guess_m_s > 0.0 ? q.u_star_guess_m_s : shao_lu_threshold_m_s(s);
  Bracket b = bracket(s, q, guess, probe);
  while (b.hi - b.lo > q.relative_tolerance * b.hi && probe.count() < q.max_probes)
    b.take(probe(0.5 * (b.lo + b.hi)));
  r.lower_m_s = b.lo;
  r.upper_m_s = b.hi;
  r.bracket_width_m_s = b.hi - b.lo;
  r.u_star_t_m_s = 0.5 * (b.lo + b.hi);
  r.t_crit_s = b.t_hi;
  r.converged = b.hi - b.lo <= q.relative_tolerance * b.hi;
  return r;
}

}  // namespace entrain::dem::experiment
