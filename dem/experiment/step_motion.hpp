// How the grains moved in the step just taken: the fastest unfrozen grain (for rest detection
// and the adaptive step), and the run's cost and displacement counters.
#pragma once

#include <cstdint>

#include "dem/experiment/wind_observer.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

class StepMotion final : public WindObserver {
 public:
  explicit StepMotion(WindRun& run) : run_(run) {}
  bool after_step(Engine& engine, const WindStep& step) override;
  /// Squared speed of the fastest unfrozen grain in the last step (0 when none moves).
  double max_speed2_m2_s2() const { return max_speed2_; }

 private:
  WindRun& run_;
  double max_speed2_ = 0.0;
};

}  // namespace entrain::dem::experiment
