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

/// The start of a rate run's steady window: delay_s after the first take-off, and no earlier than
/// delay_s after not_before_s (the wind ramp's end; 0 for a step). The one rule the count stop and
/// the rate's window share.
inline double steady_window_start_s(double first_takeoff_s, double not_before_s, double delay_s) {
  return (first_takeoff_s > not_before_s ? first_takeoff_s : not_before_s) + delay_s;
}

/// Ends the run (WindRun::ended_at_target) in the step that brings the take-offs at or after
/// the steady window's start (steady_window_start_s) to `target` (WindRunOptions::target_takeoffs > 0).
class TakeoffCountStop final : public WindObserver {
 public:
  TakeoffCountStop(std::int64_t target, double not_before_s, double delay_s, WindRun& run)
      : target_(target), not_before_(not_before_s), delay_(delay_s), run_(run) {}
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  std::int64_t target_;
  double not_before_, delay_;
  WindRun& run_;
  std::size_t seen_ = 0;      // events looked at so far
  std::int64_t counted_ = 0;  // of those, the ones in the count window
};

}  // namespace entrain::dem::experiment
