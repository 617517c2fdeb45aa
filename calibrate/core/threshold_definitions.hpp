// Both threshold definitions for every case of a store (docs/nearbed-flow.md, "Threshold
// definitions"): the seed's first take-off within the window, the rate that definition reads on
// the campaign's box (calibrate/fit/rate_threshold.hpp), and the u* at which the case's own rate
// runs reach each reference rate. `entrain-calibrate thresholds` prints it as CSV.
#pragma once

#include "calibrate/core/results.hpp"
#include "calibrate/fit/rate_threshold.hpp"

#include <string>
#include <vector>

namespace entrain::cal {

class ResultStore;

struct CaseThresholds {
  std::string id, material;
  double diameter_m = 0.0, cohesion_G = 0.0;
  int repeat = 0;
  double box_area_m2 = 0.0, window_s = 0.0;
  bool first_takeoff_found = false;
  double first_takeoff_u_star_m_s = NAN;
  double first_takeoff_rate_per_m2_s = 0.0;  // ln 2 / (A T): the rate the first take-off reads
  fit::RateThreshold at_first_takeoff_rate;  // the rate runs read at that rate
  std::vector<fit::RateThreshold> at_reference_rates;  // one per reference rate, in order
};

// Throws std::invalid_argument for a reference rate <= 0 (names it).
std::vector<CaseThresholds> threshold_definitions(const ResultStore& store, const std::vector<double>& reference_rates);
// The table as CSV: a header naming the units, a row per case.
std::string threshold_definitions_csv(const std::vector<CaseThresholds>& rows, const std::vector<double>& reference_rates);

}  // namespace entrain::cal
