// The seed's bed procedure (Sec. 2.4 steps 1-3): random grains fall freely, calm, trim at H0,
// re-calm, twice; with the project's consistent choice of H0 (docs/physics.md (part 2)).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "common/constants.hpp"
#include "dem/bed/bed_metrics.hpp"
#include "dem/core/config.hpp"
#include "dem/core/engine.hpp"
#include "dem/core/grain_sleep.hpp"

namespace entrain::dem::bed {

/// How the trim height H0 is chosen.
enum class H0Rule : std::uint8_t {
  /// H0 = h0_d * d as the seed prints (12 d). The seed's 8000 grains of 200 um only reach
  /// ~9 d, so the trim then removes nothing; the builder reports that (trimmed_total == 0).
  fixed,
  /// H0 = min(h0_d * d, surface height after the first calm - 1 d): the seed's 12 d when the
  /// deposit is tall enough, otherwise one diameter below the measured surface, so that the
  /// trim always makes a flat surface. The default.
  from_bed
};

/// Everything that shapes a bed (all of it goes into the cache key).
struct BedSpec {
  Material material;                ///< engine material (Table 1 defaults)
  double diameter_m = 200e-6;       ///< monodisperse, (0, 0.1]
  double box_x_d = 40.0, box_y_d = 20.0, box_z_d = 60.0;  ///< box in diameters, each [3, 1000]
  std::int64_t grain_count = 8000;  ///< grains inserted, [1, 10^7]
  std::uint64_t seed = 1;           ///< random insertion
  H0Rule h0_rule = H0Rule::from_bed;
  double h0_d = 12.0;               ///< seed's H0 in diameters, (1, box_z_d)
  int trims = 2;                    ///< trim + re-calm repetitions, [0, 10]
  double calm_threshold = 2.0e-3;   ///< v_max / sqrt(g d) below which the bed is calm, (0, 1)
  double dt_fraction = 0.05;        ///< dt = fraction * contact time, (0, 0.2]
  /// Insertion height in diameters (grains start in [0.5 d, insert_height_d * d]); 0 = the
  /// whole box as the seed. Small test beds use it to keep the box short; it is not offered as
  /// a validated faster route to the seed's bed (docs/physics.md (part 2)).
  double insert_height_d = 0.0;
  double max_calm_time_s = 2.0;     ///< per calm phase; beyond it the build fails, (0, 100]
  double gravity_m_s2 = common::kGravity_m_s2;
  int threads = 1;                  ///< OpenMP threads (in the key: the sum order shapes the bed)
  /// Sleeping grains in the calm phases (grains at rest are frozen until their load changes);
  /// every grain is awake again in the built bed. Off by default; in the key only when on.
  SleepSettings sleep;
};

/// Throws ConfigError naming the field ("bed.grain_count must be in [1, 1e7], got 0").
void validate_bed_spec(const BedSpec& s);

struct BedStats {
  std::int64_t grains = 0;          ///< in the final bed
  std::int64_t trimmed_total = 0;   ///< removed by all trims
  double h0_m = 0.0;                ///< trim height used
  double surface_first_calm_m = 0.0;  ///< surface height of the untrimmed deposit
  double porosity = 0.0;            ///< p: bulk slab [2 d, H0 - 2 d]
  double coordination = 0.0;        ///< mean grain-grain contacts, same slab
  double porosity_untrimmed = 0.0;  ///< same measures on the first calm deposit, slab [2 d, 6 d]
  double coordination_untrimmed = 0.0;
  double h_bed_m = 0.0;             ///< H0 - p d (Sec. 2.4 step 3)
  double solid_volume_m3 = 0.0;
  double simulated_time_s = 0.0;
  std::int64_t steps = 0;
  double particle_steps = 0.0;
  double wall_s = 0.0;
};

/// Progress of a long operation: stage name, done / total (in the stage's own unit).
struct Progress {
  std::string stage;
  double done = 0.0;
  double total = 0.0;
};
using ProgressFn = std::function<void(const Progress&)>;

/// Engine configuration of a bed spec: box 40d x 20d x 60d periodic in x and y, floor wall,
/// reflective top (Sec. 2.4), gravity, rotation and friction on, no bonds, no external force.
EngineConfig bed_engine_config(const BedSpec& s);

/// Builds the bed. Returns the engine holding the calm bed (velocities zeroed) and its stats.
/// Throws RuntimeError if a calm phase exceeds max_calm_time_s.
Engine build_bed(const BedSpec& s, BedStats& stats, const ProgressFn& progress = {});

/// The grains of an engine as a packing (lx, ly from the box).
Packing packing_of(const Engine& e);

/// Bulk statistics of a packing: porosity over [z_lo, z_hi] and coordination of the grains
/// whose centres lie there.
void measure(const Packing& p, double z_lo_m, double z_hi_m, double& porosity,
             double& coordination);

}  // namespace entrain::dem::bed
