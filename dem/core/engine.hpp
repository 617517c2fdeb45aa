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
#include "dem/core/engine_types.hpp"
#include "dem/core/error.hpp"
#include "dem/core/particles.hpp"
#include "dem/core/vec3.hpp"

namespace entrain::dem {

class Engine;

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
  /// Touching partners (grains and wall faces) of every grain at the last force evaluation,
  /// indexed as particles(); `out` is resized to size(). Read from the normal forces the force
  /// pass stores with each listed pair and wall contact (non-zero exactly while the pair touches
  /// or is bonded): one pass over the list, no geometry, so it is cheap enough to call every step.
  /// Grains added since the last evaluation count 0.
  void contact_counts(std::vector<std::uint32_t>& out) const;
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
  /// Skip the pairs of two frozen grains ("resting pairs"): their force is constant while both
  /// stay frozen (fixed overlap, no relative velocity, a bond's load fixed), so it is evaluated
  /// once when the split changes (a rebuild, a frozen flag set or cleared) and added to the
  /// grains each step; the pair kernel runs over the other pairs only. Frozen grains then also
  /// feel the walls, so that the force on a frozen grain is its true imbalance (contacts,
  /// walls, gravity, external forces). Totals equal the full evaluation up to summation order;
  /// histories are kept. Off by default (today's bits). Not saved in state files.
  void set_skip_resting_pairs(bool on);
  bool skip_resting_pairs() const;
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
