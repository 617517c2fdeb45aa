// Trajectories of grains from rest to take-off (the seed's Fig. 5): every few steps, each
// unfrozen grain whose top is above H_bed and that has started to move (faster than 0.02
// sqrt(g d)) gets a point; a grain that comes back to rest (below 2e-3 sqrt(g d)) drops its
// points and starts again when it moves. The take-off detector closes a grain's trajectory.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "dem/core/engine.hpp"
#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/trajectories.hpp"

namespace entrain::dem::experiment {

/// A pure recorder between the run's steps, so it is an Engine::StepObserver.
class TrajectoryRecorder final : public StepObserver {
 public:
  struct Settings {
    int sample = 0;                 ///< trajectories kept at most
    std::int64_t every_steps = 1;   ///< a point every this many steps
    double start_speed_m_s = 0.0;   ///< a grain's trajectory starts above this speed
    double rest_speed_m_s = 0.0;    ///< and is dropped below this one
  };
  /// Steps and time are counted from the engine's state now (the wind start).
  TrajectoryRecorder(const Settings& settings, const BedHeight& bed_height, const Engine& engine);
  void after_step(const Engine& engine) override;
  /// A grain took off with this last point: its trajectory is kept (while fewer than `sample`
  /// are) and no longer followed.
  void close(std::uint64_t id, const TrajectoryPoint& last);
  /// The trajectories kept, in take-off order.
  std::vector<Trajectory> take() { return std::move(done_); }

 private:
  bool full() const { return static_cast<int>(done_.size()) >= settings_.sample; }

  Settings settings_;
  const BedHeight& bed_height_;
  double t0_s_;
  std::int64_t step0_;
  std::unordered_map<std::uint64_t, Trajectory> moving_;  // buffers of grains on the move
  std::vector<Trajectory> done_;
};

}  // namespace entrain::dem::experiment
