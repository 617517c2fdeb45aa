// The engine's value types: what a grain starts with, the arrays an external force sees, the
// contact and bond records the queries return, the counters, the pair-kernel choice. Included
// by engine.hpp (the public face); usable on their own.
#pragma once

#include <cstddef>
#include <cstdint>

#include "dem/core/vec3.hpp"

namespace entrain::dem {

/// What a new grain starts with.
struct GrainInit {
  double radius_m = 0.0;
  Vec3 position_m;
  Vec3 velocity_m_s;
  Vec3 angular_velocity_rad_s;
  bool frozen = false;
  /// 0 = let the engine choose the next free id; otherwise must be unused.
  std::uint64_t id = 0;
};

/// Arrays handed to an ExternalForce: read the grain state, add to the force/torque
/// accumulators (which already hold the contact forces of this step). Index i < n.
struct ForceView {
  std::size_t n = 0;
  double time_s = 0.0;  ///< time at which the forces act (end of the drift of this step)
  const std::uint64_t* id = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *vx = nullptr, *vy = nullptr, *vz = nullptr;  ///< half-step velocities (Verlet)
  const double *wx = nullptr, *wy = nullptr, *wz = nullptr;
  const std::uint8_t* frozen = nullptr;
  double *fx = nullptr, *fy = nullptr, *fz = nullptr;
  double *tx = nullptr, *ty = nullptr, *tz = nullptr;
};

/// One grain-grain pair in contact (overlap >= 0) or bonded.
struct ContactInfo {
  std::uint64_t id_a = 0, id_b = 0;
  std::size_t index_a = 0, index_b = 0;
  double overlap_m = 0.0;       ///< r_a + r_b - distance; negative for a stretched bond
  double normal_force_N = 0.0;  ///< signed, > 0 repulsive, as of the last force evaluation
  bool bonded = false;
  Vec3 tangential_spring_m{0.0, 0.0, 0.0};  ///< the tangential spring's displacement (history)
};

/// A grain-wall contact.
struct WallContactInfo {
  std::uint64_t id = 0;
  std::size_t index = 0;
  int wall = 0;  ///< 0 x_lo, 1 x_hi, 2 y_lo, 3 y_hi, 4 z_lo, 5 z_hi
  double overlap_m = 0.0;
  double normal_force_N = 0.0;
};

enum class BondBreak : std::uint8_t {
  tension,    ///< spring tension k_n |delta_n| exceeded F_Phi
  shear,      ///< tangential spring force exceeded F_Phi
  separation,  ///< the pair left the neighbour list (gap beyond the skin)
  removal      ///< one of the grains was removed (Engine::remove_grains)
};

struct BrokenBond {
  std::uint64_t id_a = 0, id_b = 0;
  Vec3 position_m;   ///< contact point at breaking
  double time_s = 0.0;
  std::int64_t step = 0;
  BondBreak mode = BondBreak::tension;
  std::uint8_t reserved_[7] = {};  ///< zeroed filler of what would be padding (state file bytes)
  double force_N = 0.0;  ///< the force that exceeded F_Phi
};
static_assert(sizeof(BrokenBond) == 72, "BrokenBond has no implicit padding (state file layout)");

/// Per-step counters for diagnostics and benchmarks.
struct EngineStats {
  std::int64_t neighbour_rebuilds = 0;
  std::size_t pairs_listed = 0;   ///< half-list size after the last rebuild
  double max_displacement_per_step_m = 0.0;  ///< of the last step
};

/// Implementation of the grain-grain pair kernel (all give bit-identical results).
enum class PairKernel {
  automatic,  ///< the widest vectorised pass this CPU supports (the default)
  scalar,     ///< the reference scalar kernel (always used with bonds on); asked for, the
              ///< wall pass visits every grain too (the reference for the near-wall list)
  baseline,   ///< the block pass for baseline x86-64 (SSE2; GCC 12 leaves its pair loop scalar)
  avx2,       ///< the block pass with AVX2 transposes and vector loops
  avx512      ///< the same with AVX-512, and blocks compacted to the pairs in contact
};

}  // namespace entrain::dem
