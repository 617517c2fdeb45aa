#include "calibrate/core/threshold_definitions.hpp"

#include "calibrate/core/store.hpp"

#include <sstream>
#include <stdexcept>

namespace entrain::cal {

std::vector<CaseThresholds> threshold_definitions(const ResultStore& store, const std::vector<double>& reference_rates) {
  for (double n : reference_rates)
    if (!(n > 0.0)) throw std::invalid_argument("--rate: a reference rate must be > 0 per m^2 s, got " + std::to_string(n));
  const AccuracyPreset& p = store.campaign().accuracy;
  std::vector<CaseThresholds> rows;
  for (const CaseResult& r : store.load_all()) {
    CaseThresholds t;
    t.id = r.id;
    t.material = r.material;
    t.diameter_m = r.diameter_m;
    t.cohesion_G = r.cohesion_G;
    t.repeat = r.repeat;
    t.box_area_m2 = box_footprint_m2(p, r.diameter_m);
    t.window_s = p.threshold_window_s;
    t.first_takeoff_found = r.threshold_found;
    if (r.threshold_found) t.first_takeoff_u_star_m_s = r.u_star_t_m_s;
    t.first_takeoff_rate_per_m2_s = fit::first_takeoff_equivalent_rate_per_m2_s(t.box_area_m2, t.window_s);
    const fit::BedRecord b = to_bed_record(r);
    t.at_first_takeoff_rate = fit::rate_defined_threshold(b.rates, t.first_takeoff_rate_per_m2_s);
    for (double n : reference_rates) t.at_reference_rates.push_back(fit::rate_defined_threshold(b.rates, n));
    rows.push_back(std::move(t));
  }
  return rows;
}

namespace {

void cells(std::ostringstream& o, const fit::RateThreshold& t) {
  o << ',';
  if (t.reading != fit::RateReading::none) o << t.u_star_m_s;
  o << ',' << fit::rate_reading_name(t.reading);
}

}  // namespace

std::string threshold_definitions_csv(const std::vector<CaseThresholds>& rows, const std::vector<double>& reference_rates) {
  std::ostringstream o;
  o.precision(6);
  o << "case,material,d_um,cohesion_G,repeat,box_area_m2,window_s,first_takeoff_u_star_m_s,"
       "first_takeoff_rate_per_m2_s,rate_runs_with_takeoffs,u_star_at_first_takeoff_rate_m_s,reading";
  for (double n : reference_rates) o << ",u_star_at_" << n << "_per_m2_s_m_s,reading";
  o << "\n";
  for (const CaseThresholds& t : rows) {
    o << t.id << ',' << t.material << ',' << t.diameter_m * 1e6 << ',' << t.cohesion_G << ',' << t.repeat << ','
      << t.box_area_m2 << ',' << t.window_s << ',';
    if (t.first_takeoff_found) o << t.first_takeoff_u_star_m_s;
    o << ',' << t.first_takeoff_rate_per_m2_s << ',' << t.at_first_takeoff_rate.runs_used;
    cells(o, t.at_first_takeoff_rate);
    for (const fit::RateThreshold& r : t.at_reference_rates) cells(o, r);
    o << "\n";
  }
  return o.str();
}

}  // namespace entrain::cal
