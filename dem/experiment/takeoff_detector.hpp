// Take-off (Sec. 2.4 step 4): a grain whose centre is more than one mean diameter above H_bed
// after a step is entrained (kTakeoffCriterionHeight_d). Its event is recorded (with its path length, broken bonds and
// trajectory), it is removed from the engine, and H_bed comes down by its volume (Eq. 11).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/experiment/aero_drag.hpp"
#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/bond_tally.hpp"
#include "dem/experiment/path_lengths.hpp"
#include "dem/experiment/takeoff_launch.hpp"
#include "dem/experiment/trajectory_recorder.hpp"
#include "dem/experiment/wind_observer.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

class TakeoffDetector final : public WindObserver {
 public:
  struct Sources {
    const PathLengths& path;
    BondTally& bonds;
    TrajectoryRecorder* trajectories;  ///< nullptr: none recorded
    const LaunchTracker& launch;       ///< the launch at last contact
  };
  /// grain_volume_m3: V_p of Eq. 11; the drag's cut height follows H_bed.
  TakeoffDetector(double diameter_m, double grain_volume_m3, BedHeight& bed_height,
                  AeroDrag& drag, Sources sources, WindRun& run);
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  TakeoffEvent event_of(const ParticleStore& p, std::size_t i, double t) const;
  void remove_leaving(Engine& engine);

  double d_, grain_volume_;
  BedHeight& bed_height_;
  AeroDrag& drag_;
  Sources src_;
  WindRun& run_;
  std::vector<std::uint64_t> leaving_;
};

}  // namespace entrain::dem::experiment
