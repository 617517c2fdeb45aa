// The engine's state and the rooms that work on it. Engine::Impl holds the pieces; each room
// defines its members in its own file:
//   grains.hpp           the per-grain columns (one list: add, remove, permute, save, load)
//   engine.cpp           adding and removing grains, the public setters
//   neighbour_list.cpp   the half list: cells, stencil, pairs, history carried over a rebuild
//   walls.hpp/.cpp       the wall faces: history, near-wall lists, the wall pass
//   resting_pairs.cpp    the resting pairs (both grains frozen): split from the active ones,
//                        their constant forces kept in a column
//   force_pass.cpp       partition, packing, the scalar and vectorised pair passes, reduction,
//                        the effect switch (gravity, external forces)
//   integrator.cpp       the time-step rule, velocity Verlet, reflecting faces
//   diagnostics.cpp      contacts, bonds, energies and other queries
//   state_file.cpp       the binary state file
// The contact law itself is dem/contact/.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "dem/contact/coefficients.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/core/engine.hpp"
#include "dem/core/force_buffers.hpp"
#include "dem/core/grains.hpp"
#include "dem/core/pair_list.hpp"
#include "dem/core/pair_pass.hpp"
#include "dem/core/walls.hpp"

namespace entrain::dem {

struct Engine::Impl {
  EngineConfig cfg;
  Grains p;
  std::uint64_t next_id = 1;
  std::unordered_map<std::uint64_t, std::size_t> index;

  PairList pairs;
  Walls walls;

  // Index remapping from the pair-list numbering to the current numbering (removals); empty
  // when identity. -1 marks a removed grain.
  std::vector<std::int64_t> remap;
  std::size_t list_n = 0;  ///< number of grains when the list was built
  bool list_valid = false;
  bool forces_valid = false;

  double dt = 0.0, t_c = 0.0;
  bool dt_dirty = true;
  double skin = 0.0;
  double time = 0.0;
  std::int64_t steps = 0;
  std::vector<BrokenBond> broken;
  EngineStats stats;

  std::vector<std::shared_ptr<ExternalForce>> externals;
  std::vector<std::shared_ptr<StepObserver>> observers;
  std::vector<ThreadBuf> tbuf;
  PairKernel kernel = PairKernel::automatic;
  Engine* owner = nullptr;

  // Resting pairs (Engine::set_skip_resting_pairs): with skip_resting on, the list holds the
  // active pairs (a grain unfrozen) in [0, n_active) and the resting pairs (both frozen) after
  // them, each part in (i, j) order; the resting pairs' forces, constant while both grains stay
  // frozen, are in rest_f (8 doubles per grain, as a thread buffer) and added every step.
  // rest_dirty: the split or rest_f no longer matches the grains (a rebuild, a frozen flag).
  bool skip_resting = false;
  bool rest_dirty = true;
  std::size_t n_active = 0;
  LineVector rest_f;
  std::vector<BrokenBond> rest_broken;

  // Grain state packed for the pair kernel: the kernel touches a partner j through 1.5 cache
  // lines (x y z r | vx vy vz wx wy wz - -) instead of ten separate arrays.
  LineVector pk_a, pk_b;

  explicit Impl(const EngineConfig& c);

  // ---- grains (engine.cpp) ---------------------------------------------------------------
  int thread_count() const;
  std::size_t find(std::uint64_t id) const;
  void invalidate();
  void reindex();
  std::uint64_t add(const GrainInit& g);
  void remove(const std::vector<std::uint64_t>& ids);
  /// Current index of a pair-list index (-1 if removed or beyond).
  std::int64_t list_index(std::int32_t k) const;
  detail::PairIsa isa() const;

  // ---- neighbour list (neighbour_list.cpp) -------------------------------------------------
  /// Builds the half list. sort: re-sort grains by cell and wrap periodic positions (the step's
  /// rebuild); without it (queries after grains were added, removed or moved between steps) the
  /// grain order and positions are left as the caller set them.
  void rebuild(bool sort = true);
  /// Queries between steps need a list that matches the grains; build one without re-sorting.
  void ensure_list();
  double list_cutoff();
  void lose_unlisted_bonds(const std::vector<Pair>& carried, const std::vector<std::uint8_t>& used,
                           const double* X, const double* Y, const double* Z);
  void find_wall_near(bool clear_others);

  // ---- resting pairs (resting_pairs.cpp) -------------------------------------------------
  /// End of the pairs the kernel evaluates each step: n_active with skip_resting, else all.
  std::size_t active_end() const { return skip_resting ? n_active : pairs.size(); }
  /// The list in (i, j) order again, all pairs active (from a split list).
  void merge_pairs();
  /// Splits the list into active and resting pairs (each in (i, j) order) and re-partitions.
  void split_pairs();
  /// The list's records in (i, j) order (what a state file stores, split or not).
  std::vector<Pair> ordered_records() const;
  /// Adds rest_f to the grains' force and torque.
  void add_resting_forces();

  // ---- force pass (force_pass.cpp) ---------------------------------------------------------
  void partition();
  template <bool ROT, bool FRIC, bool BOND>
  void evaluate_resting_pairs();
  void pack();
  void compute_forces();
  template <bool ROT, bool FRIC, bool BOND>
  void contact_forces();
  template <bool ROT, bool FRIC, bool BOND>
  void pair_kernel(std::size_t kb, std::size_t ke, const KernelOut& o);
  template <bool ROT, bool FRIC>
  void pair_kernel_simd(std::size_t kb, std::size_t ke, const KernelOut& o, detail::PairPassFn pass,
                        double* scratch, std::int32_t* iscratch);
  bool bond_breaks(const contact::Coefficients& co, const contact::PairContact& c,
                   const double* xi, double hx, double hy, double hz, std::uint64_t id_i,
                   std::uint64_t id_j, const KernelOut& o) const;
  void reduce_thread_forces(std::size_t n);
  void add_gravity();
  void add_external_forces();

  // ---- integrator and time step (integrator.cpp) -------------------------------------------
  void update_dt();
  template <bool ROT>
  void kick();
  double drift(double& max_step2);
  void reflect();
  void prepare();
  void step();
  [[noreturn]] void throw_outran(double step2) const;

  // ---- queries (diagnostics.cpp) -----------------------------------------------------------
  template <class F>
  void for_each_listed_pair(F&& f) const {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const Pair q = pairs.get(k);
      const std::int64_t a = list_index(q.i), b = list_index(q.j);
      if (a < 0 || b < 0) continue;
      f(q, static_cast<std::size_t>(a), static_cast<std::size_t>(b));
    }
  }
  /// Overlap of grains a and b (nearest periodic image); n3, if given, gets the normal a -> b.
  double pair_gap_overlap(std::size_t a, std::size_t b, double* n3) const;
};

}  // namespace entrain::dem
