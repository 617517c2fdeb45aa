#include "dem/experiment/sleeping_grains.hpp"

namespace entrain::dem::experiment {

bool SleepingGrains::after_step(Engine& engine, const WindStep& step) {
  // A broken bond changes both grains' load: a sleeper among them wakes now (a bond between
  // two sleepers cannot break: its load is fixed).
  for (const BrokenBond& b : engine.broken_bonds()) {
    sleep_.wake(engine, b.id_a);
    sleep_.wake(engine, b.id_b);
  }
  sleep_.update(engine, step.time_s);
  return false;
}

}  // namespace entrain::dem::experiment
