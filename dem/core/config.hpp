// Engine configuration: material, box, walls, effect switches, time-step rule.
// All values SI. Validation (validate_config) throws ConfigError naming the field and the
// allowed range; the JSON scene parser (dem/scene/scene.hpp) fills these structures.
#pragma once

#include <cstdint>
#include <string>

#include "common/constants.hpp"
#include "common/field_ranges.hpp"
#include "common/range.hpp"
#include "dem/core/vec3.hpp"

namespace entrain::dem {

/// Contact material (one per engine; grains may differ in size). Seed Table 1 defaults. The
/// allowed range of each field is the project's one rule for it (common/field_ranges.hpp).
struct Material {
  double density_kg_m3 = 2650.0;     ///< rho_p
  double youngs_modulus_Pa = 1.0e6;  ///< E in k_n = pi d E / 4 (Eq. 4)
  double stiffness_ratio = 3.0;      ///< k* = k_n / k_s (Eq. 5)
  double friction = 0.3;             ///< mu, Coulomb cap mu |F_n| (Eq. 5)
  /// beta_n, damping ratio of the normal dashpot: c_n = 2 beta_n sqrt(m_eff k_n)
  /// (docs/physics.md, the reading of gamma_n in Eq. 4)
  double damping_normal = 0.2;
  /// beta_s, damping ratio of the tangential dashpot: c_s = 2 beta_s sqrt(m_eff k_s)
  double damping_tangential = 0.2;
};

/// What happens at one face of the box.
enum class Boundary : std::uint8_t {
  periodic,  ///< x and y only; contacts and bonds cross it
  wall,      ///< flat frictional wall with the grain-grain contact law (grain's own k_n)
  reflect,   ///< specular reflection of position and normal velocity, no contact force
  open       ///< nothing; grains may leave (they keep being integrated)
};

/// Axis-aligned box [lo, hi]. Periodic axes must be periodic on both faces.
struct Box {
  Vec3 lo{0.0, 0.0, 0.0};
  Vec3 hi{1.0, 1.0, 1.0};
  Boundary x_lo = Boundary::periodic, x_hi = Boundary::periodic;
  Boundary y_lo = Boundary::periodic, y_hi = Boundary::periodic;
  Boundary z_lo = Boundary::wall, z_hi = Boundary::reflect;
  /// What would be padding, made a zeroed member: state files write the box as raw bytes, and
  /// implicit padding carried whatever the memory held, so two identical beds hashed apart.
  std::uint8_t reserved_[2] = {0, 0};
};
static_assert(sizeof(Box) == 2 * sizeof(Vec3) + 8, "Box has no implicit padding (state file layout)");

/// Effect switches. An effect that is off costs nothing in the inner loop: the force kernel
/// and the integrator are compiled once per combination (force_pass.cpp, integrator.cpp).
struct Effects {
  bool gravity = true;          ///< body force m g
  bool rotation = true;         ///< integrate omega with I = m d^2 / 10; contact moments (Eq. 2)
  bool friction = true;         ///< tangential spring-dashpot with Coulomb cap (Eq. 5)
  bool bonds = false;           ///< breakable bonds (cohesion, Eq. 4-5 bonded branch)
  bool external_forces = true;  ///< call the registered ExternalForce hooks each step
};

/// Time step: either a fraction of the contact time t_c = pi sqrt(m_eff / k_n) of the stiffest,
/// lightest pair, or an explicit dt checked against the stable bound.
struct TimeStepRule {
  /// dt = fraction * t_c when dt_s == 0. (0, max_fraction].
  double fraction = 0.05;
  /// Explicit time step in s; 0 means "use fraction". Must be <= max_fraction * t_c unless forced.
  double dt_s = 0.0;
  /// Allow dt_s beyond the stable bound (the run may be wrong; the scene takes responsibility).
  bool force = false;
  /// The largest fraction of t_c accepted without `force`. Velocity Verlet on the linear
  /// spring is stable for omega dt < 2 (dt < 0.64 t_c); rotation-coupled tangential modes are
  /// ~8% stiffer; 0.2 t_c keeps a factor of 3 margin.
  static constexpr double max_fraction = 0.2;
};

/// Everything the engine needs besides the grains.
struct EngineConfig {
  Material material;
  Box box;
  Effects effects;
  TimeStepRule time_step;
  Vec3 gravity_m_s2{0.0, 0.0, -common::kGravity_m_s2};
  /// Bond strength F_Phi in newtons (tension and shear limit, Eq. 4-5); used when
  /// effects.bonds is on.
  double bond_strength_N = 0.0;
  /// Neighbour skin in m (pairs are listed within r_i + r_j + skin); 0 means 0.1 * max diameter.
  double skin_m = 0.0;
  /// OpenMP threads for the kernels; 0 = the OpenMP default. Results are bit-identical between
  /// runs with the same thread count.
  int threads = 1;
};

/// The allowed values of the engine's own settings (the material's are in
/// common/field_ranges.hpp). validate_config and the scene parser both check these.
namespace config_ranges {
/// TimeStepRule::fraction; up to 1 when the rule is forced.
inline constexpr common::Range kTimeStepFraction =
    common::Range::open_closed(0.0, TimeStepRule::max_fraction);
inline constexpr common::Range kForcedTimeStepFraction = common::Range::open_closed(0.0, 1.0);
inline constexpr common::Range kTimeStep_s = common::Range::open_closed(0.0, 1.0);
/// Largest |gravity_m_s2|.
inline constexpr double kMaxGravity_m_s2 = common::ranges::kGravity_m_s2.hi;
inline constexpr common::Range kBondStrength_N = common::Range::closed(0.0, 1e6);
inline constexpr common::Range kSkin_m = common::Range::closed(0.0, 1.0);
inline constexpr int kMaxThreads = 1024;
}  // namespace config_ranges

/// Throws ConfigError naming the first invalid field ("material.friction must be in [0, 10],
/// got -1").
void validate_config(const EngineConfig& cfg);

const char* to_string(Boundary b);

}  // namespace entrain::dem
