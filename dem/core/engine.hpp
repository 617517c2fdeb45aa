// The DEM engine: spheres with linear spring-dashpot contacts, tangential history with a
// Coulomb cap, breakable bonds, periodic x/y, walls, velocity Verlet (seed Eq. 1-5;
// docs/physics.md states every reading).
//
// Use:
//   EngineConfig cfg;  ...            // or entrain::dem::parse_engine_config(json) (scene.hpp)
//   Engine eng(cfg);
//   eng.add_grain({radius, position});
//   eng.add_external_force(drag);     // optional, called each step after contacts
//   eng.run(1000);
//
// Between steps the caller may add/remove grains, freeze/unfreeze them, set velocities and
// positions, switch effects and form bonds; the engine rebuilds its neighbour list at the start
// of the next step and keeps contact history (by id) for pairs that still exist. Grain indices
// change only inside step()/run() (cell re-sorting) and on removal; queries between steps
// (contacts, energies, bonds) never re-order grains.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/core/config.hpp"
#include "dem/core/error.hpp"
#include "dem/core/particles.hpp"
#include "dem/core/vec3.hpp"

namespace entrain::dem {

class Engine;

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

/// A force model outside the contact law (fluid drag, lift, ...). Called once per step after
/// the contact forces and before the second half-kick, only while effects.external_forces is on.
/// It must not throw for ordinary states; an exception propagates out of Engine::step().
class ExternalForce {
 public:
  virtual ~ExternalForce() = default;
  virtual void add_forces(const ForceView& view) = 0;
};

/// Called after every completed step (take-off detection, output, ...). It may not add or
/// remove grains from inside the call; it may record what to do and do it after step() returns.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void after_step(const Engine& engine) = 0;
};

/// One grain-grain pair in contact (overlap >= 0) or bonded.
struct ContactInfo {
  std::uint64_t id_a = 0, id_b = 0;
  std::size_t index_a = 0, index_b = 0;
  double overlap_m = 0.0;       ///< r_a + r_b - distance; negative for a stretched bond
  double normal_force_N = 0.0;  ///< signed, > 0 repulsive, as of the last force evaluation
  bool bonded = false;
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
  separation  ///< the pair left the neighbour list (gap beyond the skin), or a grain was removed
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

class Engine {
 public:
  /// Validates cfg (ConfigError naming the field).
  explicit Engine(const EngineConfig& cfg);
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  // ---- grains --------------------------------------------------------------------------------
  /// Adds a grain between steps; returns its id. Radius must be > 0, position finite.
  std::uint64_t add_grain(const GrainInit& g);
  /// Removes a grain (its bonds are reported as broken with mode separation).
  void remove_grain(std::uint64_t id);
  void remove_grains(const std::vector<std::uint64_t>& ids);
  bool contains(std::uint64_t id) const;
  /// Current array index of a grain; throws ConfigError for an unknown id.
  std::size_t index_of(std::uint64_t id) const;
  void set_frozen(std::uint64_t id, bool frozen);
  void set_position(std::uint64_t id, Vec3 p_m);
  void set_velocity(std::uint64_t id, Vec3 v_m_s);
  void set_angular_velocity(std::uint64_t id, Vec3 w_rad_s);
  /// Zero all translational and angular velocities (bed calming).
  void zero_velocities();
  /// Push overlapping grains apart geometrically (positions only, velocities untouched, frozen
  /// grains do not move) until no grain-grain overlap exceeds max_overlap_fraction of the
  /// smaller diameter, or max_iterations sweeps are done. For grains placed overlapping (a
  /// scene, an insertion): the elastic energy of deep overlaps would otherwise be released as
  /// speeds of order omega_0 * overlap. Returns the largest remaining overlap / diameter.
  double relax_overlaps(double max_overlap_fraction = 0.01, int max_iterations = 1000);
  const ParticleStore& particles() const;
  std::size_t size() const;

  // ---- hooks ---------------------------------------------------------------------------------
  void add_external_force(std::shared_ptr<ExternalForce> f);
  void clear_external_forces();
  void add_observer(std::shared_ptr<StepObserver> o);
  void clear_observers();

  // ---- running -------------------------------------------------------------------------------
  /// One velocity-Verlet step. Throws RuntimeError if a grain moved more than the skin in the
  /// step or a non-finite position appeared; throws ConfigError if dt is over-large.
  void step();
  void run(std::int64_t steps);
  double time_s() const;
  std::int64_t step_count() const;
  /// The time step in use (from the rule; recomputed when grains are added).
  double dt_s() const;
  /// t_c = pi sqrt(m_eff / k_n) of the stiffest, lightest pair present (grain-grain and
  /// grain-wall). 0 when there are no grains.
  double contact_time_s() const;
  const EngineConfig& config() const;
  void set_effects(const Effects& e);
  void set_gravity(Vec3 g_m_s2);
  /// Change the time-step rule (validated; applied at the next step).
  void set_time_step(const TimeStepRule& rule);

  // ---- contacts and bonds --------------------------------------------------------------------
  /// Grain-grain pairs with overlap >= 0 or a bond, from the last force evaluation.
  std::vector<ContactInfo> contacts() const;
  std::vector<WallContactInfo> wall_contacts() const;
  std::size_t contact_count() const;
  /// Bond every current grain-grain contact (overlap >= 0). Needs effects.bonds on.
  /// Returns the number of new bonds.
  std::size_t form_bonds();
  /// Bond the current contacts for which choose(id_a, id_b) is true.
  std::size_t form_bonds(const std::function<bool(std::uint64_t, std::uint64_t)>& choose);
  void set_bond_strength(double F_phi_N);
  std::size_t bond_count() const;
  const std::vector<BrokenBond>& broken_bonds() const;
  void clear_broken_bonds();

  // ---- energies and diagnostics --------------------------------------------------------------
  double kinetic_energy_J() const;            ///< translational + rotational
  double translational_energy_J() const;
  double rotational_energy_J() const;
  /// Elastic energy stored in normal and tangential springs (grain-grain and walls).
  double elastic_energy_J() const;
  /// Gravitational potential energy - m g . x summed (reference at the origin).
  double potential_energy_J() const;
  Vec3 momentum_kg_m_s() const;
  double max_speed_m_s() const;
  const EngineStats& stats() const;
  /// For tests and benchmarks: choose the pair kernel. Returns false (and changes nothing) when
  /// this CPU lacks the requested ISA. Not saved in state files.
  bool set_pair_kernel(PairKernel k);
  /// "scalar", "baseline", "avx2" or "avx512": what the next force evaluation uses.
  std::string pair_kernel_name() const;

  // ---- state ---------------------------------------------------------------------------------
  /// Binary state file (config, grains, pair list with history, bonds, time): a run resumed from
  /// it continues bit-identically (same thread count). Throws RuntimeError on I/O failure.
  void save_state(const std::string& path) const;
  static Engine load_state(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace entrain::dem
