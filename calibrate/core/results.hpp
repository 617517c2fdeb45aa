// What one finished case leaves on disk (cases/<id>.json in the result store) and how it feeds
// the fits. Everything the report needs is here, so the report never reruns anything.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/core/campaign.hpp"
#include "calibrate/fit/scheme_fit.hpp"

namespace entrain::cal {

// The launch at last contact of a take-off (docs/physics.md (part 2), "Two launch records"):
// the grain's state in the first step after it last touched a grain or wall.
struct LaunchRecord {
  double speed_m_s = 0.0;
  double alpha_deg = 0.0;  // atan2(w, u)
  double beta_deg = 0.0;   // atan(v/u)
  double time_s = 0.0;     // since wind start
  double height_above_bed_d = 0.0;  // centre above H_bed, in d
  double h_bed_m = 0.0;
  double position_m[3] = {0.0, 0.0, 0.0};
  double velocity_m_s[3] = {0.0, 0.0, 0.0};
};

struct TakeoffRecord {
  TakeoffRecord() = default;
  TakeoffRecord(double speed, double alpha, double beta, double time)
      : speed_m_s(speed), alpha_deg(alpha), beta_deg(beta), time_s(time) {}
  double speed_m_s = 0.0;
  double alpha_deg = 0.0;  // atan2(w, u)
  double beta_deg = 0.0;   // atan(v/u)
  double time_s = 0.0;     // since wind start
  // At the seed's criterion the record above; the launch at last contact beside it (absent in
  // stores written before it was recorded).
  bool has_last_contact = false;
  LaunchRecord last_contact;
};

// The first bond the wind broke in a threshold probe of a bonded bed.
struct BrokenBondRecord {
  std::string mode;               // tension | shear | separation
  double direction[3] = {0.0, 0.0, 1.0};  // lower to upper grain centre, unit
  double from_vertical_deg = 0.0;
  double from_downstream_deg = 0.0;
  double exposure_d = 0.0;        // top of the upper grain above H_bed, in d
  double time_s = 0.0;            // since wind start
};

// One probe of the threshold search.
struct ProbeRecord {
  double u_star_m_s = 0.0;
  bool entrained = false;
  double first_takeoff_s = -1.0;
  bool has_broken_bond = false;
  BrokenBondRecord first_broken_bond;
};

struct RateRecord {
  double u_star_m_s = 0.0;
  double rate_per_m2_s = 0.0;
  double rate_sigma_per_m2_s = 0.0;
  std::int64_t count_in_window = 0;
  double window_start_s = 0.0, window_end_s = 0.0;
  bool steady = false;
  bool ended_eroded = false;  // the bed came down by rate_max_erosion_d: run and window ended there
  double t_first_s = -1.0;  // first take-off at this u* (Fig. 4); -1 if none
  std::vector<TakeoffRecord> takeoffs;  // every take-off of the run
};

struct CaseResult {
  // identity (copied from the CaseSpec; checked on load)
  std::string id;
  std::string bed_key;
  std::string material;
  double density_kg_m3 = 0.0;
  double diameter_m = 0.0;
  double cohesion_G = 0.0;
  int repeat = 0;
  std::uint64_t bed_seed = 0, run_seed = 0;
  // threshold search
  bool threshold_found = false;
  double u_star_t_m_s = 0.0;
  double bracket_lo_m_s = 0.0, bracket_hi_m_s = 0.0;
  double t_crit_s = -1.0;
  double threshold_guess_m_s = 0.0;  // where the search started (0: not recorded)
  std::string threshold_note;  // why no threshold, when not found
  std::vector<ProbeRecord> probes;  // the search's probes, in order (empty in older stores)
  // The take-off criterion's height above H_bed in d (the height the criterion's launch record
  // refers to; the scheme's reference height). Stores written before it was recorded used 1 d.
  double takeoff_criterion_height_d = 1.0;
  // bed
  double porosity = 0.0;
  double h_bed_m = 0.0;
  std::int64_t grains = 0;
  bool bed_from_cache = false;
  // rates at the campaign's u*
  std::vector<RateRecord> rates;
  // cost
  double wall_s = 0.0;
  double particle_steps = 0.0;
  // The same split by phase (what dominates the cost): bed build (0 when the bed came from the
  // cache), threshold probes, rate runs.
  double bed_wall_s = 0.0, threshold_wall_s = 0.0, rates_wall_s = 0.0;
  // CPU time of the case's thread, by phase: the cost measure that a loaded machine does not
  // inflate (the wall times above do).
  double cpu_s = 0.0, bed_cpu_s = 0.0, threshold_cpu_s = 0.0, rates_cpu_s = 0.0;
  double bed_particle_steps = 0.0, threshold_particle_steps = 0.0, rates_particle_steps = 0.0;
  int threshold_probes = 0;
  int threshold_probes_at_rest = 0;  ///< probes ended early, the bed at rest (no take-off)
  std::string runner;
};

nlohmann::json to_json(const CaseResult& r);
// Throws std::invalid_argument naming the missing or malformed field.
CaseResult case_result_from_json(const nlohmann::json& j);

// The fit's view of a case (degrees to radians; u* relative rules already resolved).
fit::BedRecord to_bed_record(const CaseResult& r);

// A result that starts from a spec's identity (runners fill the rest).
CaseResult result_skeleton(const CaseSpec& s);

}  // namespace entrain::cal
