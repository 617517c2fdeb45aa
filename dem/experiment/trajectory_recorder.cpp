#include "dem/experiment/trajectory_recorder.hpp"

#include <cmath>
#include <utility>

namespace entrain::dem::experiment {

TrajectoryRecorder::TrajectoryRecorder(const Settings& settings, const BedHeight& bed_height,
                                       const Engine& engine)
    : settings_(settings), bed_height_(bed_height), t0_s_(engine.time_s()),
      step0_(engine.step_count()) {}

void TrajectoryRecorder::after_step(const Engine& engine) {
  const std::int64_t k = engine.step_count() - step0_ - 1;  // index of the step just taken
  if (k % settings_.every_steps != 0 || full()) return;
  const ParticleStore& p = engine.particles();
  const double t = engine.time_s() - t0_s_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i] || p.z[i] + p.radius[i] < bed_height_.value_m()) continue;
    const double sp = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    auto it = moving_.find(p.id[i]);
    if (it == moving_.end()) {
      if (sp < settings_.start_speed_m_s) continue;
      it = moving_.emplace(p.id[i], Trajectory{p.id[i], {}}).first;
    } else if (sp < settings_.rest_speed_m_s) {
      moving_.erase(it);  // back at rest: the trajectory starts again when it moves
      continue;
    }
    it->second.points.push_back({t, p.x[i], p.y[i], p.z[i], sp});
  }
}

void TrajectoryRecorder::close(std::uint64_t id, const TrajectoryPoint& last) {
  const auto it = moving_.find(id);
  if (it == moving_.end()) return;
  if (!full()) {
    it->second.points.push_back(last);
    done_.push_back(std::move(it->second));
  }
  moving_.erase(it);
}

}  // namespace entrain::dem::experiment
