// Running the accuracy study and keeping its results on disk so that a killed study resumes
// without recomputing anything finished (docs/accuracy.md, "Resume").
//
//   <out>/study.json            the definition of the latest run (informational; the report's input)
//   <out>/results/<name>.json   one finished configuration: quantities, noise, CPU and wall time,
//                               bound to config_hash(); written atomically when it finishes
//   <out>/runs/<name>/          the configuration's calibration result store (cases/<id>.json,
//                               bed-cache/), so a configuration killed half-way keeps its
//                               finished cases
//   <out>/cpu/<name>/<id>.json  CPU time of each finished case (thread CPU, getrusage)
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/core/execute.hpp"
#include "calibrate/study/study.hpp"

namespace entrain::cal::study {

struct ConfigResult {
  std::string name;
  std::string hash;          // config_hash() it was computed for
  nlohmann::json config;     // config_to_json()
  Quantities value;          // the five quantities
  Quantities rel_se;         // their relative standard errors (bootstrap over beds)
  double cpu_s = 0.0;        // sum over cases of the case's thread CPU time
  double case_wall_s = 0.0;  // sum over cases of the case's wall time
  double bed_wall_s = 0.0;   // of which building the beds (the share a campaign amortises
                             // over the cohesion levels that share a bed)
  double particle_steps = 0.0;
  std::size_t cases = 0;
  std::size_t thresholds_found = 0;
  std::size_t takeoffs = 0;
  std::string note;  // why quantities are missing, when they are
};

nlohmann::json to_json(const ConfigResult& r);
// Throws StudyError naming the malformed field.
ConfigResult config_result_from_json(const nlohmann::json& j);

std::string result_path(const std::string& out_dir, const std::string& config);
std::string run_dir(const std::string& out_dir, const std::string& config);

// The finished configurations of `d` found in out_dir, in definition order. A result file of
// a configuration whose definition changed (other hash) or that cannot be read is an error
// (StudyError saying which file and what to do), never silently recomputed or mixed.
std::vector<ConfigResult> load_finished(const std::string& out_dir, const StudyDefinition& d);

struct StudyProgress {
  std::size_t configs_total = 0;
  std::size_t configs_done = 0;      // including those found finished at start
  std::size_t configs_resumed = 0;   // found finished at start
  std::string current;               // configuration running now ("" when none)
  std::size_t current_cases_done = 0, current_cases_total = 0;
  std::vector<std::string> running;  // cases running now, "id (stage, 40%)"
  double elapsed_s = 0.0;
  double eta_s = -1.0;               // -1: unknown yet
  std::string last_finished;         // configuration that just finished, with its CPU time
};

struct StudyOptions {
  int threads = 1;  // worker threads, one case (bed) each
  double progress_interval_s = 5.0;
  std::function<void(const StudyProgress&)> on_progress;
};

// The relative cost the ETA assumes for a configuration: integrated grains x simulated time /
// dt_fraction x repeats (beds, threshold probes and rate runs). Only ratios matter.
double predicted_cost(const StudyDefinition& d, const StudyConfig& c);

// Runs every configuration of `d` not yet finished in out_dir, saving each at once; returns
// all results (resumed and new) in definition order. A configuration with failed cases throws
// StudyError after saving its finished cases (a rerun retries the failed ones).
std::vector<ConfigResult> run_study(const StudyDefinition& d, const std::string& out_dir,
                                    const RunnerFactory& make_runner, const StudyOptions& options);

// Recomputes a configuration's result from its finished cases (the fits and the bootstrap).
ConfigResult summarise(const StudyDefinition& d, const StudyConfig& c, const std::vector<CaseResult>& cases,
                       const std::vector<double>& case_cpu_s);

}  // namespace entrain::cal::study
