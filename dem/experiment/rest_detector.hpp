// A bed at rest (WindRunOptions::stop_at_rest): for the hold on end, every unfrozen grain
// slower than the rest speed, and the fastest no faster (within 1%) in the hold's second half
// than in its first. A grain starting to roll out, or rocking ever wider, speeds up; a settling
// bed decays, a lone roller keeps its speed.
#pragma once

#include "dem/experiment/step_motion.hpp"
#include "dem/experiment/wind_observer.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

class RestDetector final : public WindObserver {
 public:
  /// steady_from_s: the time (since the wind's start) from which the wind is steady, the end of
  /// its ramp (0 for a step): a hold starts no earlier, since a bed at rest under a rising wind
  /// may move again.
  RestDetector(double rest_speed_m_s, double hold_s, double steady_from_s, const StepMotion& motion,
               WindRun& run);
  /// Ends the run (WindRun::ended_at_rest, at_rest_from_s) once the bed has been at rest for
  /// the hold.
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  /// Starts a hold at time t with the fastest squared speed v2.
  void start_hold(double t, double v2);

  double still2_;  // rest speed squared: speeds are compared as squares
  double hold_s_;
  double steady_from_s_;
  const StepMotion& motion_;
  WindRun& run_;
  double since_ = -1.0;              // start of the current hold; -1: not at rest
  double half_max2_[2] = {0.0, 0.0};  // fastest squared speed in each half of the hold
};

}  // namespace entrain::dem::experiment
