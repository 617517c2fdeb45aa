// The threshold u*t of a case (seed Sec. 2.4, Fig. 4): the smallest u* that entrains a first
// grain within the threshold window, found by bracketing and bisection of wind runs.
#pragma once

#include <vector>

#include "dem/experiment/case_spec.hpp"
#include "dem/experiment/wind_run.hpp"

namespace entrain::dem::experiment {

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

/// Throws ConfigError naming the field and its allowed range.
void validate_threshold_search(const ThresholdSearch& q);

struct ThresholdProbe {
  double u_star_m_s = 0.0;
  bool entrained = false;
  double first_takeoff_s = -1.0;
  bool ended_at_rest = false;    ///< no take-off: the bed came to rest before the window's end
  double simulated_s = 0.0;      ///< time the probe ran
  FirstBrokenBond first_broken_bond;  ///< of a bonded bed: the first bond the wind broke
};

struct ThresholdResult {
  double u_star_t_m_s = 0.0;     ///< midpoint of the final bracket
  double lower_m_s = 0.0;        ///< largest u* with no take-off within the window
  double upper_m_s = 0.0;        ///< smallest u* with a take-off within the window
  double bracket_width_m_s = 0.0;
  double t_crit_s = 0.0;         ///< first take-off time at upper_m_s (Fig. 4's response time)
  double window_s = 0.0;         ///< threshold_window_length_s(spec), after the ramp
  bool converged = false;        ///< bracket reached the tolerance within max_probes
  std::vector<ThresholdProbe> probes;
  RunCost cost;                  ///< all probes together
};

/// Smallest u* that entrains a first grain within threshold_window_length_s(spec) after the
/// wind's ramp (spec.wind_ramp_s; first take-off times count from the wind's start): bracket by
/// growth factors, then bisect. Assumes entrainment within the window is monotone in u* on one
/// bed. Throws RuntimeError if no bracket is found within max_probes.
ThresholdResult find_threshold(const CaseSpec& s, const PreparedBed& bed,
                               const ThresholdSearch& search = {},
                               const ProgressFn& progress = {});

}  // namespace entrain::dem::experiment
