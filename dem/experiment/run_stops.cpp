#include "dem/experiment/run_stops.hpp"

namespace entrain::dem::experiment {

bool FirstTakeoffStop::after_step(Engine&, const WindStep&) { return !run_.events.empty(); }

bool ErosionStop::after_step(Engine&, const WindStep&) {
  // The 1e-12 lets a drop summed grain by grain meet a limit that is an exact number of grains.
  if (!(run_.h_bed_start_m - bed_height_.value_m() >= max_erosion_ * (1.0 - 1e-12))) return false;
  run_.ended_eroded = true;
  return true;
}

bool TakeoffCountStop::after_step(Engine&, const WindStep&) {
  if (run_.first_takeoff_s < 0.0) return false;
  // The window's start as measure_rate computes it, and its test: an event at the start counts.
  const double start = steady_window_start_s(run_.first_takeoff_s, not_before_, delay_);
  for (; seen_ < run_.events.size(); ++seen_)
    if (!(run_.events[seen_].time_s < start)) ++counted_;
  if (counted_ < target_) return false;
  run_.ended_at_target = true;
  return true;
}

}  // namespace entrain::dem::experiment
