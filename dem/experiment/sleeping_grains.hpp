// Sleeping grains in a wind run (CaseSpec::sleep): the engine's GrainSleep (dem/core/
// grain_sleep.hpp) driven after every step, and woken where a bond of a sleeper broke in the
// step (read before the bond tally clears the engine's list). The drag acts on sleepers
// (AeroDrag::set_drag_frozen), so a rising drag wakes them; the deep layer takes over a sleeper
// it reaches (DeepGrains::set_sleep) and never thaws one it did not freeze.
#pragma once

#include "dem/core/grain_sleep.hpp"
#include "dem/experiment/wind_observer.hpp"

namespace entrain::dem::experiment {

class SleepingGrains final : public WindObserver {
 public:
  SleepingGrains(const SleepRule& rule, Engine& engine) : sleep_(rule, engine) {}
  bool after_step(Engine& engine, const WindStep& step) override;
  GrainSleep& sleep() { return sleep_; }
  const GrainSleep& sleep() const { return sleep_; }

 private:
  GrainSleep sleep_;
};

}  // namespace entrain::dem::experiment
