// The study's outputs from its saved results: the comparison against the reference, the CSV
// table, the noise floor, the gnuplot work-precision plot script and a Markdown summary.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/study/study_run.hpp"

namespace entrain::cal::study {

// Reads back definition_to_json(); throws StudyError naming the field.
StudyDefinition definition_from_json(const nlohmann::json& j);

struct ComparisonRow {
  std::string name, factor, description;
  bool is_reference = false;
  double cpu_s = 0.0, case_wall_s = 0.0;
  double bed_share = 0.0;  // share of the wall time spent building beds
  std::size_t cases = 0, takeoffs = 0, thresholds_found = 0;
  Quantities value;
  Quantities error;  // relative error against the reference
  Quantities noise;  // noise_of_difference(reference se, own se): errors below it are not resolved
  double combined_error = 0.0;
  double combined_noise = 0.0;
  std::string note;       // from the result: why quantities are missing
  bool on_front = false;  // Pareto-optimal in (CPU time, combined error); never the reference
};

struct NoiseFloor {
  Quantities reference_value;
  Quantities reference_rel_se;
  Quantities floor;       // sqrt(2) x reference relative se: the error two runs at reference
                          // statistics show from noise alone
  double combined = 0.0;  // combined() of floor
};

struct Comparison {
  std::vector<ComparisonRow> rows;  // definition order
  NoiseFloor floor;
  std::string reference;
  double u_star_eval_m_s = 0.0;
};

// Throws StudyError if the reference has no result.
Comparison compare(const StudyDefinition& d, const std::vector<ConfigResult>& results);

std::string comparison_csv(const Comparison& c);
std::string noise_floor_csv(const Comparison& c);
std::string summary_markdown(const Comparison& c, const StudyDefinition& d);

// Writes accuracy.csv, noise-floor.csv, summary.md, the plot data wp-*.dat and the gnuplot
// script work-precision.gp (which writes work-precision.png) into out_dir. Returns the path of
// the script; running it is the command's business.
std::string write_outputs(const Comparison& c, const StudyDefinition& d, const std::string& out_dir);

}  // namespace entrain::cal::study
