// Bonds broken per grain since the wind started (TakeoffEvent::bonds_broken): every record the
// engine reports after a step is counted for both grains, then cleared. Bonds that ended because
// a grain was removed (BondBreak::removal) are not counted: the removal is the run's own doing
// (a take-off leaving the box, the deep layer parked), not a bond the wind broke.
#pragma once

#include <cstdint>
#include <unordered_map>

#include "dem/experiment/wind_observer.hpp"

namespace entrain::dem::experiment {

/// A WindObserver, not an Engine::StepObserver: it clears the engine's records after counting
/// them. Records left between steps (bonds of grains the deep-grain layer parks) are counted
/// with the next step's.
class BondTally final : public WindObserver {
 public:
  bool after_step(Engine& engine, const WindStep& step) override;
  int count(std::uint64_t id) const;
  /// Drops a grain that left the run.
  void forget(std::uint64_t id) { broken_.erase(id); }

 private:
  std::unordered_map<std::uint64_t, int> broken_;
};

}  // namespace entrain::dem::experiment
