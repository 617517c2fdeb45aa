#include "dem/experiment/run_stops.hpp"

namespace entrain::dem::experiment {

bool FirstTakeoffStop::after_step(Engine&, const WindStep&) { return !run_.events.empty(); }

bool ErosionStop::after_step(Engine&, const WindStep&) {
  // The 1e-12 lets a drop summed grain by grain meet a limit that is an exact number of grains.
  if (!(run_.h_bed_start_m - bed_height_.value_m() >= max_erosion_ * (1.0 - 1e-12))) return false;
  run_.ended_eroded = true;
  return true;
}

}  // namespace entrain::dem::experiment
