// One entrainment case of a campaign (seed Sec. 2.2-2.4), the stable API the calibration
// driver (calibrate/) calls: the case spec, the cached bed, the threshold search and the rate
// run. The library never prints: long work reports through the progress callback.
//
//   CaseSpec spec;                      // sand 200 um, Table 1 defaults
//   spec.bond_strength_G = 10;
//   PreparedBed bed = prepare_bed(spec, "/path/to/cache", progress);
//   ThresholdResult t = find_threshold(spec, bed, progress);
//   RateResult r = measure_rate(spec, bed, 0.5, progress);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/bed/bed_builder.hpp"
#include "dem/bed/bed_cache.hpp"
#include "dem/experiment/takeoff.hpp"
#include "dem/experiment/trajectories.hpp"
#include "dem/fluid/aero.hpp"
#include "dem/fluid/air.hpp"

namespace entrain::dem::experiment {

using bed::Progress;
using bed::ProgressFn;

struct CaseSpec {
  // ---- material (Table 1) ----
  double density_kg_m3 = 2650.0;   ///< sand 2650, snow 910
  double diameter_m = 200e-6;
  double youngs_modulus_Pa = 1.0e6;
  double stiffness_ratio = 3.0;
  double friction = 0.3;
  double damping_normal = 0.2;
  double damping_tangential = 0.2;
  /// F_Phi in units of the grain weight G = m g, [0, 1000]. Bonds form on every contact of the
  /// calm bed when the wind starts (docs/physics.md (part 2)). 0 = no cohesion.
  double bond_strength_G = 0.0;

  // ---- bed (shapes the cached bed) ----
  double box_x_d = 40.0, box_y_d = 20.0, box_z_d = 60.0;
  std::int64_t grain_count = 8000;
  std::uint64_t bed_seed = 1;
  bed::H0Rule h0_rule = bed::H0Rule::from_bed;
  double h0_d = 12.0;
  double insert_height_d = 0.0;    ///< 0 = whole box (seed); see BedSpec
  double dt_fraction = 0.05;       ///< dt = fraction * contact time, (0, 0.2]

  // ---- air and wind ----
  fluid::Air air;
  double kappa = 0.4;
  double z0_d = 1.0 / 30.0;        ///< z0 = d / 30 (Bagnold), in diameters
  /// Optional tabulated profile (z above H_bed in m, u in m/s) given at u* = table_u_star_m_s;
  /// other u* scale it linearly. Empty = Eq. 10 log law.
  std::vector<double> wind_table_z_m, wind_table_u_m_s;
  double table_u_star_m_s = 0.0;
  fluid::AeroOptions aero;         ///< lift, shading: off by default

  // ---- time windows ----
  /// Threshold: a u* entrains when the first take-off happens within this window, (0, 100] s.
  /// Default 0.1 s, chosen by convergence: on the test bed the threshold found with windows of
  /// 0.02 / 0.05 / 0.1 / 0.2 s is 0.44 / 0.296 / 0.268 / 0.268 m/s, so 0.1 s is the shortest
  /// window whose doubling leaves it inside the 3% bracket (docs/physics.md (part 2)).
  double threshold_window_s = 0.1;
  /// Rate run: total simulated time after wind start, (0, 100] s.
  double rate_duration_s = 0.05;
  /// Rate run: the steady window starts this long after the first take-off, [0, duration).
  double rate_transient_s = 0.01;
  /// Number of blocks the steady window is cut into for the steadiness test, [2, 100].
  int rate_blocks = 5;
  /// Rate run: the run and its window end once the bed surface has come down this many
  /// diameters (Eq. 11, from the take-offs), so that the rate is that of the bed the threshold
  /// was found on, not of a bed blown down towards its floor: a bonded bed above its threshold
  /// is lifted whole within the run, and a window that runs on past that counts the bed's
  /// inventory, not its rate (docs/physics.md (part 2), "A bed that erodes"). 0 = off,
  /// else [0.25, 1000].
  double rate_max_erosion_d = 2.0;

  // ---- cost ----
  /// Grains whose centre lies deeper than frozen_depth_d * d below H_bed are frozen (not
  /// integrated, still contact partners), re-evaluated every refreeze_every_steps as H_bed
  /// lowers. Grains more than 2 d below the frozen layer's top touch only frozen grains: they
  /// are parked out of the engine (exact) and brought back, frozen, as the bed lowers.
  /// 0 = no freezing. [0, 1000].
  double frozen_depth_d = 0.0;
  std::int64_t refreeze_every_steps = 200;
  int threads = 1;

  // ---- outputs ----
  /// Trajectories (CSV + VTK polylines) of up to this many entrained grains, from rest to
  /// take-off, written to trajectory_dir by measure_rate. 0 = none.
  int trajectory_sample = 0;
  std::int64_t trajectory_every_steps = 20;
  std::string trajectory_dir;
};

/// Throws ConfigError naming the field and its allowed range.
void validate_case_spec(const CaseSpec& s);

/// The bed spec of a case (the fields that shape the bed).
bed::BedSpec bed_spec_of(const CaseSpec& s);

struct PreparedBed {
  std::string state_path;  ///< engine state of the calm bed
  bed::BedStats stats;     ///< porosity p, coordination, H0, H_bed = H0 - p d, ...
  bool from_cache = false;
  std::string key_hash;
};

/// Builds the case's bed or loads it from cache_dir (keyed by every parameter that shapes it).
PreparedBed prepare_bed(const CaseSpec& s, const std::string& cache_dir,
                        const ProgressFn& progress = {});

/// Cost counters of a run.
struct RunCost {
  std::int64_t steps = 0;
  double particle_steps = 0.0;  ///< sum over steps of the integrated (unfrozen) grains
  double wall_s = 0.0;
};

/// Outcome of one wind run at fixed u* on a fresh copy of the bed.
struct WindRun {
  double u_star_m_s = 0.0;
  double duration_s = 0.0;            ///< simulated time run
  /// Base time step: spec.dt_fraction of the contact time. A step is halved (as often as
  /// needed) while the fastest grain would cross more than half the neighbour skin in it, and
  /// doubled back, never above dt_s, once it would cross less than a quarter.
  double dt_s = 0.0;
  double dt_min_s = 0.0;              ///< smallest step taken
  std::int64_t dt_changes = 0;        ///< how often the step was halved or doubled
  double max_step_displacement_m = 0.0;  ///< largest move of one grain in one step
  std::vector<TakeoffEvent> events;
  double first_takeoff_s = -1.0;      ///< -1: none
  double h_bed_start_m = 0.0, h_bed_end_m = 0.0;
  std::int64_t grains_start = 0, grains_end = 0;  ///< grains_end + events.size() == grains_start
  std::int64_t frozen_end = 0;         ///< frozen support grains at the end
  std::int64_t parked_end = 0;         ///< grains below the support, out of the engine (exact)
  RunCost cost;
  std::vector<Trajectory> trajectories;  ///< up to spec.trajectory_sample, rest to take-off
  /// The run ended before duration_s because the bed came to rest (WindRunOptions::stop_at_rest);
  /// at_rest_from_s is when the rest that ended it began (-1: not at rest).
  bool ended_at_rest = false;
  double at_rest_from_s = -1.0;
  /// The run ended before duration_s because the bed surface had come down by
  /// WindRunOptions::max_erosion_m (take-offs of the run's last step included).
  bool ended_eroded = false;
};

struct WindRunOptions {
  double duration_s = 0.05;
  bool stop_at_first_takeoff = false;
  /// End the run once the bed is at rest: for rest_hold_t_ref sqrt(d / g) on end, every unfrozen
  /// grain slower than rest_speed_v_ref sqrt(g d), and the fastest no faster (within 1%) in
  /// the hold's second half than in its first, so nothing speeds up. The wind is steady and the
  /// drag depends on the grains' positions and velocities only, so such a bed stays as it is:
  /// the run's outcome stands for the whole duration (docs/physics.md (part 2), "A probe that
  /// comes to rest"). A settling bed decays to the round-off floor (~1e-12 sqrt(g d)); a lone
  /// grain rolling on the frictionless floor of an unfrozen bed keeps ~1e-4 sqrt(g d) and lifts
  /// nothing. Spin is not counted: rotation that moves a grain shows in its velocity.
  bool stop_at_rest = false;
  double rest_speed_v_ref = 1e-4;   ///< (0, 1e-2]
  double rest_hold_t_ref = 1.0;     ///< [0.1, 100]
  /// End the run once H_bed (Eq. 11) has come down this far from its start; 0 = never.
  double max_erosion_m = 0.0;
};

/// Runs the wind at u* on the prepared bed (loaded afresh) for duration_s.
WindRun run_wind(const CaseSpec& s, const PreparedBed& bed, double u_star_m_s,
                 const WindRunOptions& opt, const ProgressFn& progress = {});

struct ThresholdSearch {
  /// Initial guess; 0 = Shao & Lu (Eq. 12, A_N = 0.111) with gamma = F_Phi / d.
  double u_star_guess_m_s = 0.0;
  double growth = 1.5;              ///< bracketing factor, (1, 10]
  /// First bracketing factor; each further step squares it, up to growth. 0 = growth from the
  /// start (a fixed factor). A small first step pays off when the guess is good: a guess within
  /// 10% is bracketed by two probes, not by a factor-1.5 bracket that then needs three
  /// bisections (docs/calibration.md, "Threshold search").
  double initial_growth = 0.0;
  double relative_tolerance = 0.02; ///< stop when (hi - lo) <= tol * hi, (0, 1)
  int max_probes = 24;
  /// A probe whose bed comes to rest ends there without take-off (WindRunOptions::stop_at_rest):
  /// the same outcome as the whole window, at a fraction of its cost for probes below the
  /// threshold. Off: every probe below the threshold runs the whole window.
  bool stop_at_rest = true;
};

struct ThresholdProbe {
  double u_star_m_s = 0.0;
  bool entrained = false;
  double first_takeoff_s = -1.0;
  bool ended_at_rest = false;    ///< no take-off: the bed came to rest before the window's end
  double simulated_s = 0.0;      ///< time the probe ran
};

struct ThresholdResult {
  double u_star_t_m_s = 0.0;     ///< midpoint of the final bracket
  double lower_m_s = 0.0;        ///< largest u* with no take-off within the window
  double upper_m_s = 0.0;        ///< smallest u* with a take-off within the window
  double bracket_width_m_s = 0.0;
  double t_crit_s = 0.0;         ///< first take-off time at upper_m_s (Fig. 4's response time)
  double window_s = 0.0;
  bool converged = false;        ///< bracket reached the tolerance within max_probes
  std::vector<ThresholdProbe> probes;
  RunCost cost;                  ///< all probes together
};

/// Smallest u* that entrains a first grain within spec.threshold_window_s: bracket by
/// growth factors, then bisect. Assumes entrainment within the window is monotone in u* on one
/// bed. Throws RuntimeError if no bracket is found within max_probes.
ThresholdResult find_threshold(const CaseSpec& s, const PreparedBed& bed,
                               const ThresholdSearch& search = {},
                               const ProgressFn& progress = {});

struct RateResult {
  double u_star_m_s = 0.0;
  double rate_per_m2_s = 0.0;              ///< grains per m^2 per s over the steady window
  double rate_uncertainty_per_m2_s = 0.0;  ///< Poisson: sqrt(n) / (A T)
  double window_start_s = 0.0, window_end_s = 0.0;
  std::int64_t count_in_window = 0;
  /// Steadiness: chi-square of the block counts against a constant rate (rate_blocks blocks);
  /// steady when its p-value >= 0.01 and the first-half and second-half rates agree within 3
  /// combined standard deviations.
  bool steady = false;
  double steadiness_p_value = 0.0;
  std::vector<std::int64_t> block_counts;
  double t_crit_s = -1.0;                  ///< first take-off time at this u*
  /// All events, bed heights, counts, cost; run.ended_eroded: the bed came down by
  /// spec.rate_max_erosion_d before rate_duration_s, and the window ended with the run.
  WindRun run;
};

/// Rate at u*: a wind run of spec.rate_duration_s; the steady window starts
/// spec.rate_transient_s after the first take-off and ends at the end of the run. A run whose
/// bed comes down by spec.rate_max_erosion_d ends there; its window then starts no later than
/// the take-off that brought the bed down by half that depth, so that it holds at least the
/// second half of the eroded grains (docs/physics.md (part 2), "A bed that erodes").
RateResult measure_rate(const CaseSpec& s, const PreparedBed& bed, double u_star_m_s,
                        const ProgressFn& progress = {});

/// A threshold already measured on the same bed at another bond strength.
struct KnownThreshold {
  double bond_strength_G = 0.0;
  double u_star_t_m_s = 0.0;
};

/// Starting guess for find_threshold on a bed whose thresholds at other bond strengths are
/// known (docs/calibration.md, "Threshold search"), from the form of Eq. 12, u*t^2 linear in
/// F_Phi: none known -> Shao & Lu; one -> that value plus Shao & Lu's change of u*t^2 between the
/// two bond strengths; two or more -> the straight line of u*t^2 through the two known
/// points nearest in F_Phi. Entries with a non-positive or non-finite u*t are ignored; the
/// result is at least the largest known u*t at a weaker bond (thresholds grow with cohesion).
/// points_used (if given) gets how many known thresholds the guess rests on: 0, 1 or 2.
double threshold_guess_m_s(const CaseSpec& s, const std::vector<KnownThreshold>& known,
                           int* points_used = nullptr);

/// Shao & Lu (2000) threshold, Eq. 12 square-root form, A_N = 0.111, gamma = F_Phi / d.
double shao_lu_threshold_m_s(const CaseSpec& s);

}  // namespace entrain::dem::experiment
