// The launch at last contact (docs/physics.md (part 2), "Two launch records"): the state in
// which an entrained grain left its last contact with any grain or wall, beside the seed's
// record at the criterion height (TakeoffEvent). From there on only gravity and the air act on
// it, so a host that flies grains from the bed surface starts them from this record.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/experiment/bed_height.hpp"
#include "dem/experiment/takeoff.hpp"
#include "dem/experiment/wind_observer.hpp"

namespace entrain::dem::experiment {

/// Grains are followed while their centre is less than this many diameters below H_bed: the
/// surface layer (centres at H_bed +- d / 2) and the layer beneath it. A grain crosses the band
/// in many steps (it moves less than half the neighbour skin per step), so one that takes off
/// is seen in it, touching, before it leaves.
inline constexpr double kLaunchBandBelow_d = 1.0;

/// A WindObserver, called after the step and before take-off detection. Each step it reads the
/// engine's per-grain contact counts (Engine::contact_counts, one pass over the pair list) and,
/// for the unfrozen grains in the band, keeps: touching now, or the state of the first step in
/// which the grain was found free after touching (a grain that lands and leaves again
/// overwrites it; one first seen in the band already free keeps the state it was first seen
/// in). Kept by engine slot, realigned by id only when the engine reorders grains (as
/// PathLengths).
class LaunchTracker final : public WindObserver {
 public:
  LaunchTracker(double diameter_m, const BedHeight& bed_height);
  bool after_step(Engine& engine, const WindStep& step) override;
  /// The launch at last contact of the grain in slot i of the engine's current order; `now`
  /// (its state this step) when it touches a grain or wall now, or was never in the band.
  GrainState launch_of_slot(std::size_t i, const GrainState& now) const;

 private:
  enum Phase : std::uint8_t { unseen = 0, touching = 1, free_flight = 2 };
  void sync(const ParticleStore& p);

  double d_, band_m_;
  const BedHeight& bed_height_;
  std::vector<std::uint64_t> ids_;
  std::vector<std::uint8_t> phase_;
  std::vector<GrainState> launch_;
  std::vector<std::uint32_t> contacts_;
};

}  // namespace entrain::dem::experiment
