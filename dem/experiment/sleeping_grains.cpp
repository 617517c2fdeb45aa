#include "dem/experiment/sleeping_grains.hpp"

#include <cmath>

namespace entrain::dem::experiment {

SleepRule sleep_rule_of(const CaseSpec& s, double g) {
  SleepRule r;
  r.speed_m_s = s.sleep.speed_v_ref * std::sqrt(g * s.diameter_m);
  r.sleep_accel_m_s2 = s.sleep.force_G * g;
  r.wake_accel_m_s2 = s.sleep.wake_force_G * g;
  r.hold_s = s.sleep.hold_t_ref * std::sqrt(s.diameter_m / g);
  return r;
}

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
