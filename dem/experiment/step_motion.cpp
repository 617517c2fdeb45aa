#include "dem/experiment/step_motion.hpp"

#include <algorithm>

namespace entrain::dem::experiment {

bool StepMotion::after_step(Engine& engine, const WindStep& step) {
  run_.max_step_displacement_m =
      std::max(run_.max_step_displacement_m, engine.stats().max_displacement_per_step_m);
  const ParticleStore& p = engine.particles();
  std::int64_t active = 0;
  double v2max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i]) continue;
    ++active;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    v2max = std::max(v2max, v2);
  }
  max_speed2_ = v2max;
  run_.cost.particle_steps += static_cast<double>(active);
  run_.cost.steps = step.index + 1;
  return false;
}

}  // namespace entrain::dem::experiment
