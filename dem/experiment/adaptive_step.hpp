// The wind run's time step (WindRun::dt_s): the contact rule's step, halved (as often as
// needed) while the fastest grain would cross more than half the neighbour skin in it (the
// engine refuses more than the skin), doubled back, never above the contact rule's step, while
// it would cross less than a quarter at twice the step.
//
// A fixed bound from the wind speed would cost the strong winds of cohesive beds (2x a 50 G
// threshold) a step ~10x smaller than the contacts need, although no grain on the bed moves
// near the wind speed: a grain is removed one d above H_bed, long before drag (relaxation time
// ~0.1-1 s) brings it there. Drag adds at most ~1e-2 m/s per step, so the fastest grain's speed
// is a safe bound for the next step, and the engine still refuses any move beyond the skin.
#pragma once

#include <cstdint>

#include "dem/experiment/step_motion.hpp"
#include "dem/experiment/wind_observer.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

class AdaptiveStep final : public WindObserver {
 public:
  /// rule: the contact rule the engine runs with (restored when the step is back to it).
  AdaptiveStep(const TimeStepRule& rule, double skin_m, const Engine& engine,
               const StepMotion& motion, WindRun& run);
  /// The step the engine takes next. The engine's own step: parked grains coming back
  /// (DeepGrains) or removed ones change the contact rule's bound, so time is read from the
  /// engine, never summed from a stale dt.
  double next_dt_s(const Engine& engine);
  /// Chooses the next step from the fastest grain of the one just taken.
  bool after_step(Engine& engine, const WindStep& step) override;
  /// The step as last read from the engine or chosen.
  double dt_s() const { return dt_; }

 private:
  TimeStepRule rule_;
  double skin_;
  const StepMotion& motion_;
  WindRun& run_;
  double dt_base_;  // the contact rule's step; follows the grains in the box
  double dt_;
  int level_ = 0;   // dt = dt_base / 2^level
};

}  // namespace entrain::dem::experiment
