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

struct TakeoffRecord {
  double speed_m_s = 0.0;
  double alpha_deg = 0.0;  // atan2(w, u)
  double beta_deg = 0.0;   // atan(v/u)
  double time_s = 0.0;     // since wind start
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
