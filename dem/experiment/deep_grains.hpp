// Deep grains (CaseSpec::frozen_depth_d): grains deeper than the frozen depth below H_bed are
// frozen (still contact partners, not integrated); frozen grains more than the support depth
// below the frozen layer's top touch only frozen grains and are parked out of the engine
// (exact for an unbonded bed); as H_bed lowers, parked grains come back frozen and frozen ones
// thaw. A bonded bed is frozen but never parked: a parked grain would come back without its bonds
// and their tangential history, and a thawed grain must still be held by the layer below.
// The deep layer thaws and parks only grains it froze itself: a grain asleep (GrainSleep) that
// the layer reaches is taken over (set_sleep), and one above it is never woken here.
#pragma once

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "dem/core/grain_sleep.hpp"
#include "dem/core/engine.hpp"
#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/wind_observer.hpp"

namespace entrain::dem::experiment {

class DeepGrains final : public WindObserver {
 public:
  /// park: whether grains below the support layer leave the engine (false for bonded beds).
  DeepGrains(double depth_m, double support_m, std::int64_t every_steps,
             const BedHeight& bed_height, bool park)
      : depth_(depth_m), support_(support_m), every_(every_steps), bed_height_(bed_height),
        park_(park) {}
  /// Before the first step: freeze, then park what was frozen.
  void settle(Engine& engine);
  /// Re-evaluates the layers every `every_steps` steps.
  bool after_step(Engine& engine, const WindStep& step) override;
  std::int64_t parked() const { return static_cast<std::int64_t>(parked_.size()); }
  /// The run's sleeping grains, whose sleepers the layer takes over as it reaches them.
  void set_sleep(GrainSleep* sleep) { sleep_ = sleep; }
  /// Whether the grain is frozen by the deep layer.
  bool owns(std::uint64_t id) const { return mine_.count(id) != 0; }

 private:
  void update(Engine& engine, double h_bed_m);
  void bring_back(Engine& engine, double park_below_m);

  double depth_, support_;
  std::int64_t every_;
  const BedHeight& bed_height_;
  bool park_;
  std::vector<GrainInit> parked_;
  std::unordered_set<std::uint64_t> mine_;  ///< grains the layer froze (in the engine)
  GrainSleep* sleep_ = nullptr;
};

}  // namespace entrain::dem::experiment
