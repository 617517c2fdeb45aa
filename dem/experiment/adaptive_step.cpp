#include "dem/experiment/adaptive_step.hpp"

#include <algorithm>
#include <cmath>

namespace entrain::dem::experiment {

AdaptiveStep::AdaptiveStep(const TimeStepRule& rule, double skin_m, const Engine& engine,
                           const StepMotion& motion, WindRun& run)
    : rule_(rule), skin_(skin_m), motion_(motion), run_(run), dt_base_(engine.dt_s()),
      dt_(dt_base_) {}

double AdaptiveStep::next_dt_s(const Engine& engine) {
  dt_ = engine.dt_s();
  if (level_ == 0) dt_base_ = dt_;
  return dt_;
}

bool AdaptiveStep::after_step(Engine& engine, const WindStep&) {
  const double vmax = std::sqrt(motion_.max_speed2_m2_s2());
  int want = level_;
  while (vmax * (dt_base_ / std::ldexp(1.0, want)) > 0.5 * skin_ && want < 40) ++want;
  while (want > 0 && vmax * (dt_base_ / std::ldexp(1.0, want - 1)) < 0.25 * skin_) --want;
  if (want == level_) return false;
  level_ = want;
  dt_ = dt_base_ / std::ldexp(1.0, level_);
  TimeStepRule r = rule_;
  if (level_ > 0) r.dt_s = dt_;
  engine.set_time_step(r);
  ++run_.dt_changes;
  run_.dt_min_s = std::min(run_.dt_min_s, dt_);
  return false;
}

}  // namespace entrain::dem::experiment
