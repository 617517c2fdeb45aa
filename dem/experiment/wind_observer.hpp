// The wind run (wind_run.hpp) is a loop of engine steps; what it does besides stepping is done
// by observers, each one idea (take-off, deep grains, rest, adaptive step, ...).
//
// Two kinds, by what they need:
//  - Engine::StepObserver (dem/core/engine.hpp), called from inside Engine::step(): for
//    recorders that only read the step's grains (path lengths, trajectories). Its contract
//    forbids changing the grains, and the engine does not call it while it holds no grain.
//  - WindObserver below, called by the run loop after step() has returned, in the order the
//    run registers them: for observers that change the engine (take-off removes grains, deep
//    grains freeze, park and bring back grains, the adaptive step sets the time step), that
//    must see every step, an emptied engine's included (the run's clock, rest detection), or
//    that end the run.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/core/engine.hpp"

namespace entrain::dem::experiment {

/// The step the run has just taken.
struct WindStep {
  std::int64_t index = 0;  ///< 0 for the first step after the wind started
  double time_s = 0.0;     ///< time since the wind started, at the end of the step
  double dt_s = 0.0;       ///< length of the step
};

class WindObserver {
 public:
  virtual ~WindObserver() = default;
  /// Called after each step; may change the engine between steps. Returns true to end the run
  /// (the observers after it are not called for this step).
  virtual bool after_step(Engine& engine, const WindStep& step) = 0;
};

/// Calls the observers in order until one ends the run; true if one did.
inline bool notify(const std::vector<WindObserver*>& observers, Engine& engine,
                   const WindStep& step) {
  for (WindObserver* o : observers)
    if (o->after_step(engine, step)) return true;
  return false;
}

}  // namespace entrain::dem::experiment
