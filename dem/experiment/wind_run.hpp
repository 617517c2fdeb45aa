// One wind run at fixed u* on a fresh copy of a prepared bed (seed Sec. 2.4 step 4): the
// engine steps under the drag of the wind profile, and the observers (wind_observer.hpp)
// record take-offs and end the run.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/experiment/bond_tally.hpp"
#include "dem/experiment/case_spec.hpp"
#include "dem/experiment/takeoff.hpp"
#include "dem/experiment/trajectories.hpp"

namespace entrain::dem::experiment {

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
  std::int64_t frozen_end = 0;         ///< frozen grains at the end (support and sleepers)
  /// Sleeping grains (CaseSpec::sleep): asleep at the end, put to sleep and woken in the run.
  std::int64_t sleeping_end = 0, sleep_falls = 0, sleep_wakes = 0;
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
  /// The first bond the wind broke (found = false: none, or an unbonded bed).
  FirstBrokenBond first_broken_bond;
  /// The run ended before duration_s because WindRunOptions::target_takeoffs take-offs had come
  /// in its count window (the last of them in the run's last step).
  bool ended_at_target = false;
};

struct WindRunOptions {
  double duration_s = 0.05;
  bool stop_at_first_takeoff = false;
  /// Track every take-off's launch at last contact (TakeoffEvent::last_contact); off, the record
  /// is the criterion's state. Threshold probes, which keep only the first take-off's time, leave
  /// it off: the tracker reads the engine and changes nothing, so the outcome is the same.
  bool record_launch = true;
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
  /// End the run in the step that brings the take-offs at or after first take-off +
  /// target_delay_s (and after target_not_before_s + target_delay_s: the ramp's end) to
  /// target_takeoffs (a rate run stopped at a target count); 0 = never.
  std::int64_t target_takeoffs = 0;
  double target_not_before_s = 0.0;
  double target_delay_s = 0.0;
};

/// Runs the wind at u* on the prepared bed (loaded afresh) for duration_s.
WindRun run_wind(const CaseSpec& s, const PreparedBed& bed, double u_star_m_s,
                 const WindRunOptions& opt, const ProgressFn& progress = {});

}  // namespace entrain::dem::experiment
