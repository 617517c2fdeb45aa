// Bonds broken per grain since the wind started (TakeoffEvent::bonds_broken): every record the
// engine reports after a step is counted for both grains, then cleared. Bonds that ended because
// a grain was removed (BondBreak::removal) are not counted: the removal is the run's own doing
// (a take-off leaving the box, the deep layer parked), not a bond the wind broke.
#pragma once

#include <cstdint>
#include <unordered_map>

#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/wind_observer.hpp"

namespace entrain::dem::experiment {

/// The first bond the wind broke in a run (docs/physics.md (part 2), "How bonded beds fail"):
/// how it broke, which way the bond pointed, how exposed its upper grain was, and when.
struct FirstBrokenBond {
  bool found = false;
  BondBreak mode = BondBreak::tension;
  std::uint64_t upper_grain_id = 0, lower_grain_id = 0;  ///< by centre height
  /// Unit vector from the lower grain's centre to the upper one's (nearest periodic image) at
  /// the end of the step the bond broke in.
  Vec3 direction;
  double from_vertical_deg = 0.0;    ///< acos(direction.z), [0, 180]
  double from_downstream_deg = 0.0;  ///< atan2(direction.y, direction.x), (-180, 180]; 0: +x
  double exposure_d = 0.0;           ///< top of the upper grain above H_bed, in d
  double time_s = 0.0;               ///< since the wind started (the end of that step)
};

/// "tension", "shear", "separation" or "removal".
const char* bond_break_name(BondBreak m);

/// A WindObserver, not an Engine::StepObserver: it clears the engine's records after counting
/// them. Records left between steps (bonds of grains the deep-grain layer parks) are counted
/// with the next step's.
class BondTally final : public WindObserver {
 public:
  BondTally() = default;
  /// Also records the run's first broken bond (first_broken()), its exposure against H_bed.
  BondTally(const BedHeight& bed_height, double diameter_m)
      : bed_height_(&bed_height), d_(diameter_m) {}
  bool after_step(Engine& engine, const WindStep& step) override;
  const FirstBrokenBond& first_broken() const { return first_; }
  int count(std::uint64_t id) const;
  /// Drops a grain that left the run.
  void forget(std::uint64_t id) { broken_.erase(id); }

 private:
  void record_first(const Engine& engine, const BrokenBond& b, double time_s);

  std::unordered_map<std::uint64_t, int> broken_;
  const BedHeight* bed_height_ = nullptr;
  double d_ = 0.0;
  FirstBrokenBond first_;
};

}  // namespace entrain::dem::experiment
