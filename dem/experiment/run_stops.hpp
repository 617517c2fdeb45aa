// Ends of a wind run other than its duration: the first take-off (threshold probes), and the
// bed surface come down by the allowed erosion (rate runs).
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

}  // namespace entrain::dem::experiment
