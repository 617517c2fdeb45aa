// Ends of a wind run other than its duration: the first take-off (threshold probes), the bed
// surface come down by the allowed erosion, and a target count of take-offs (rate runs).
#pragma once

#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/wind_observer.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

/// Ends the run once a grain has taken off.
class FirstTakeoffStop final : public WindObserver {
 public:
  explicit FirstTakeoffStop(const WindRun& run) : run_(run) {}
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  const WindRun& run_;
};

/// Ends the run (WindRun::ended_eroded) once H_bed has come down by max_erosion_m from its
/// start (WindRunOptions::max_erosion_m > 0).
class ErosionStop final : public WindObserver {
 public:
  ErosionStop(double max_erosion_m, const BedHeight& bed_height, WindRun& run)
      : max_erosion_(max_erosion_m), bed_height_(bed_height), run_(run) {}
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  double max_erosion_;
  const BedHeight& bed_height_;
  WindRun& run_;
};

/// Ends the run (WindRun::ended_at_target) in the step that brings the take-offs at or after
/// first take-off + delay_s to `target` (WindRunOptions::target_takeoffs > 0).
class TakeoffCountStop final : public WindObserver {
 public:
  TakeoffCountStop(std::int64_t target, double delay_s, WindRun& run)
      : target_(target), delay_(delay_s), run_(run) {}
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  std::int64_t target_;
  double delay_;
  WindRun& run_;
  std::size_t seen_ = 0;      // events looked at so far
  std::int64_t counted_ = 0;  // of those, the ones in the count window
};

}  // namespace entrain::dem::experiment
