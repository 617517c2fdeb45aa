// Path length of each grain since the wind started (TakeoffEvent::path_length_m): the integral
// of |v| dt over the steps, for the unfrozen grains.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/core/engine.hpp"

namespace entrain::dem::experiment {

/// Kept by engine slot: the engine reorders its grains only when it rebuilds its lists or adds
/// or removes grains, so ids are matched to slots only then, not once per grain and step
/// through a hash map. A pure recorder, so it is an Engine::StepObserver.
class PathLengths final : public StepObserver {
 public:
  void after_step(const Engine& engine) override;
  /// Path length of the grain in slot i of the engine's current order (valid until the grains
  /// change).
  double at_slot(std::size_t i) const { return len_[i]; }

 private:
  /// Realigns the lengths with the engine's current order.
  void sync(const ParticleStore& p);

  std::vector<std::uint64_t> ids_;
  std::vector<double> len_;
};

}  // namespace entrain::dem::experiment
