// JSON form of an experiment scene (entrain-experiment): the case spec and what to run.
// Unknown keys are errors naming the key; numbers are range-checked with the JSON pointer.
//
// {
//   "case": {
//     "material": {"density_kg_m3", "diameter_m", "youngs_modulus_Pa", "stiffness_ratio",
//                  "friction", "damping_normal", "damping_tangential", "bond_strength_G"},
//     "bed":      {"box_d": [x, y, z], "grain_count", "seed", "h0_rule": "from_bed"|"fixed",
//                  "h0_d", "insert_height_d", "dt_fraction", "h_bed_porosity": "measured"|p},
//     "air":      {"density_kg_m3", "kinematic_viscosity_m2_s"},
//     "wind":     {"kappa", "z0_d", "table": {"z_m": [...], "u_m_s": [...], "u_star_m_s"},
//                  "ramp_s"},
//     "effects":  {"lift", "lift_coefficient", "shading", "shading_slope"},
//     "windows":  {"threshold_s", "rate_duration_s", "rate_transient_s", "rate_blocks",
//                  "rate_max_erosion_d", "threshold_t_ref"},
//     "frozen_depth_d", "refreeze_every_steps", "threads",
//     "sleep":    {"enabled", "speed_v_ref", "force_G", "wake_force_G", "hold_t_ref"}
//   },
//   "cache_dir": "bed-cache",
//   "threshold": {"enabled", "u_star_guess_m_s", "growth", "relative_tolerance", "max_probes"},
//   "rate":      {"u_star_m_s": [u1, u2, ...]},
//   "outputs":   {"directory", "trajectory_sample", "trajectory_every_steps", "progress"}
// }
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/experiment/entrainment_case.hpp"

namespace entrain::dem::experiment {

struct ExperimentScene {
  CaseSpec spec;
  std::string cache_dir = "bed-cache";
  bool threshold = false;
  ThresholdSearch search;
  std::vector<double> rate_u_star_m_s;
  std::string output_dir = "experiment-out";
  bool progress = true;
};

/// Throws ConfigError "<pointer>: ..." naming the field.
ExperimentScene parse_experiment_scene(const nlohmann::json& j);
ExperimentScene load_experiment_scene(const std::string& path);

/// The launch at last contact of one event, with its speed, alpha and beta as TakeoffEvent
/// defines them.
nlohmann::json to_json(const GrainState& s);
/// The launch at last contact of every event, as columns in event order (the events CSV's rows).
nlohmann::json last_contact_columns(const std::vector<TakeoffEvent>& events);
nlohmann::json to_json(const TakeoffEvent& e);
nlohmann::json to_json(const bed::BedStats& s);
/// A probe's first broken bond (written only where a probe broke one).
nlohmann::json to_json(const FirstBrokenBond& b);
nlohmann::json to_json(const ThresholdResult& t);
/// The rate result without its events (write those with write_events_csv), but with their
/// launch at last contact as columns ("last_contact") and the criterion's height in d.
nlohmann::json to_json(const RateResult& r);

/// One row per take-off: grain_id,time_s,x_m,...,alpha_deg,beta_deg,bonds_broken,path_length_m.
void write_events_csv(const std::string& path, const std::vector<TakeoffEvent>& ev);

}  // namespace entrain::dem::experiment
