// Take-off events (Sec. 2.4 step 4): a grain whose centre passes H_bed + d is entrained.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/core/vec3.hpp"

namespace entrain::dem::experiment {

/// The seed's take-off criterion (Sec. 2.4 step 4): a grain whose centre is this many mean
/// diameters above H_bed is entrained. Written into every case result as the height the
/// criterion's launch record refers to.
inline constexpr double kTakeoffCriterionHeight_d = 1.0;

/// A grain's state at one step of a wind run (LaunchTracker, takeoff_launch.hpp).
struct GrainState {
  double time_s = 0.0;  ///< since the wind started
  Vec3 position_m;      ///< as the engine holds it (periodic x, y wrapped at its rebuilds)
  Vec3 velocity_m_s;
  double h_bed_m = 0.0; ///< bed height at that step
  double height_above_bed_d = 0.0;  ///< (z - h_bed_m) / d
};

struct TakeoffEvent {
  std::uint64_t grain_id = 0;
  double time_s = 0.0;           ///< since the wind started
  Vec3 position_m;
  Vec3 velocity_m_s;
  Vec3 angular_velocity_rad_s;
  double speed_m_s = 0.0;        ///< |v|, the seed's CV before normalisation
  /// alpha = atan2(w, u) in degrees: the seed's atan(w/u), kept in (0, 180) for w > 0 so that a
  /// backward take-off is not folded onto a forward one.
  double alpha_deg = 0.0;
  /// beta = atan(v/u) in degrees, as printed ((-90, 90)).
  double beta_deg = 0.0;
  int bonds_broken = 0;          ///< bonds of this grain broken between wind start and take-off
  double path_length_m = 0.0;    ///< distance travelled (integral of |v| dt) since wind start
  double h_bed_m = 0.0;          ///< bed height at take-off
  /// The launch at last contact: the grain's state in the first step after it last touched a
  /// grain or wall before this take-off (its take-off state when it still touched one then).
  GrainState last_contact;
};

/// alpha and beta of a take-off velocity (degrees), as TakeoffEvent defines them.
double takeoff_alpha_deg(Vec3 v);
double takeoff_beta_deg(Vec3 v);

}  // namespace entrain::dem::experiment
