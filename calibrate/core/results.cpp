#include "calibrate/core/results.hpp"

#include <cmath>
#include <stdexcept>

#include "common/constants.hpp"

namespace entrain::cal {
namespace {

using nlohmann::json;

template <class T>
T field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument(where + ": missing field \"" + key + "\"");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw std::invalid_argument(where + ": field \"" + key + "\" has the wrong type (" + e.what() + ")");
  }
}

// The launch at last contact of a rate run's take-offs, as columns in take-off order.
json launch_to_json(const std::vector<TakeoffRecord>& takeoffs) {
  json sp = json::array(), al = json::array(), be = json::array(), ti = json::array(), hd = json::array(),
       hb = json::array(), pos = json::array(), vel = json::array();
  for (const TakeoffRecord& t : takeoffs) {
    const LaunchRecord& l = t.last_contact;
    sp.push_back(l.speed_m_s);
    al.push_back(l.alpha_deg);
    be.push_back(l.beta_deg);
    ti.push_back(l.time_s);
    hd.push_back(l.height_above_bed_d);
    hb.push_back(l.h_bed_m);
    pos.push_back({l.position_m[0], l.position_m[1], l.position_m[2]});
    vel.push_back({l.velocity_m_s[0], l.velocity_m_s[1], l.velocity_m_s[2]});
  }
  return {{"speed_m_s", sp}, {"alpha_deg", al}, {"beta_deg", be}, {"time_s", ti},
          {"height_above_bed_d", hd}, {"h_bed_m", hb}, {"position_m", pos}, {"velocity_m_s", vel}};
}

void launch_from_json(const json& l, const std::string& wr, std::vector<TakeoffRecord>& takeoffs) {
  const auto sp = field<std::vector<double>>(l, "speed_m_s", wr);
  const auto al = field<std::vector<double>>(l, "alpha_deg", wr);
  const auto be = field<std::vector<double>>(l, "beta_deg", wr);
  const auto ti = field<std::vector<double>>(l, "time_s", wr);
  const auto hd = field<std::vector<double>>(l, "height_above_bed_d", wr);
  const auto hb = field<std::vector<double>>(l, "h_bed_m", wr);
  const auto pos = field<std::vector<std::vector<double>>>(l, "position_m", wr);
  const auto vel = field<std::vector<std::vector<double>>>(l, "velocity_m_s", wr);
  const std::size_t n = takeoffs.size();
  for (std::size_t k : {sp.size(), al.size(), be.size(), ti.size(), hd.size(), hb.size(), pos.size(), vel.size()})
    if (k != n) throw std::invalid_argument(wr + ": columns differ in length from the take-offs");
  for (std::size_t i = 0; i < n; ++i) {
    if (pos[i].size() != 3 || vel[i].size() != 3)
      throw std::invalid_argument(wr + ": position_m and velocity_m_s rows must be [x, y, z]");
    LaunchRecord& r = takeoffs[i].last_contact;
    r = {sp[i], al[i], be[i], ti[i], hd[i], hb[i], {pos[i][0], pos[i][1], pos[i][2]},
         {vel[i][0], vel[i][1], vel[i][2]}};
    takeoffs[i].has_last_contact = true;
  }
}

json probes_to_json(const std::vector<ProbeRecord>& probes) {
  json out = json::array();
  for (const ProbeRecord& p : probes) {
    json j = {{"u_star_m_s", p.u_star_m_s}, {"entrained", p.entrained}, {"first_takeoff_s", p.first_takeoff_s}};
    if (p.has_broken_bond) {
      const BrokenBondRecord& b = p.first_broken_bond;
      j["first_broken_bond"] = {{"mode", b.mode},
                                {"direction", {b.direction[0], b.direction[1], b.direction[2]}},
                                {"from_vertical_deg", b.from_vertical_deg},
                                {"from_downstream_deg", b.from_downstream_deg},
                                {"exposure_d", b.exposure_d},
                                {"time_s", b.time_s}};
    }
    out.push_back(j);
  }
  return out;
}

ProbeRecord probe_from_json(const json& q, const std::string& wr) {
  ProbeRecord p;
  p.u_star_m_s = field<double>(q, "u_star_m_s", wr);
  p.entrained = field<bool>(q, "entrained", wr);
  p.first_takeoff_s = field<double>(q, "first_takeoff_s", wr);
  if (!q.contains("first_broken_bond")) return p;
  const json b = q["first_broken_bond"];
  const std::string wb = wr + " first_broken_bond";
  p.has_broken_bond = true;
  BrokenBondRecord& r = p.first_broken_bond;
  r.mode = field<std::string>(b, "mode", wb);
  const auto dir = field<std::vector<double>>(b, "direction", wb);
  if (dir.size() != 3) throw std::invalid_argument(wb + ": direction must be [x, y, z]");
  for (int k = 0; k < 3; ++k) r.direction[k] = dir[k];
  r.from_vertical_deg = field<double>(b, "from_vertical_deg", wb);
  r.from_downstream_deg = field<double>(b, "from_downstream_deg", wb);
  r.exposure_d = field<double>(b, "exposure_d", wb);
  r.time_s = field<double>(b, "time_s", wb);
  return p;
}

// One rate run of a case result; `wr` names it in errors.
RateRecord rate_from_json(const json& q, const std::string& wr) {
  RateRecord x;
  x.u_star_m_s = field<double>(q, "u_star_m_s", wr);
  x.rate_per_m2_s = field<double>(q, "rate_per_m2_s", wr);
  x.rate_sigma_per_m2_s = field<double>(q, "rate_sigma_per_m2_s", wr);
  x.count_in_window = field<std::int64_t>(q, "count_in_window", wr);
  x.window_start_s = field<double>(q, "window_start_s", wr);
  x.window_end_s = field<double>(q, "window_end_s", wr);
  x.steady = field<bool>(q, "steady", wr);
  // Absent in stores written by versions whose rate runs had no erosion end: those never ended so.
  x.ended_eroded = q.contains("ended_eroded") ? field<bool>(q, "ended_eroded", wr) : false;
  x.t_first_s = field<double>(q, "t_first_s", wr);
  const json t = field<json>(q, "takeoffs", wr);
  const auto sp = field<std::vector<double>>(t, "speed_m_s", wr + " takeoffs");
  const auto al = field<std::vector<double>>(t, "alpha_deg", wr + " takeoffs");
  const auto be = field<std::vector<double>>(t, "beta_deg", wr + " takeoffs");
  const auto ti = field<std::vector<double>>(t, "time_s", wr + " takeoffs");
  if (al.size() != sp.size() || be.size() != sp.size() || ti.size() != sp.size())
    throw std::invalid_argument(wr + " takeoffs: columns differ in length");
  for (std::size_t i = 0; i < sp.size(); ++i) x.takeoffs.push_back({sp[i], al[i], be[i], ti[i]});
  if (t.contains("last_contact")) launch_from_json(t["last_contact"], wr + " takeoffs last_contact", x.takeoffs);
  return x;
}

// The case's fields as they stood before the launch and probe records (to_json adds those).
json case_json_fields(const CaseResult& r, const json& rates);

}  // namespace

json to_json(const CaseResult& r) {
  json rates = json::array();
  for (const RateRecord& q : r.rates) {
    // Take-offs as columns: compact and quick to parse for thousands of events.
    json sp = json::array(), al = json::array(), be = json::array(), ti = json::array();
    for (const TakeoffRecord& t : q.takeoffs) {
      sp.push_back(t.speed_m_s);
      al.push_back(t.alpha_deg);
      be.push_back(t.beta_deg);
      ti.push_back(t.time_s);
    }
    json takeoffs = {{"speed_m_s", sp}, {"alpha_deg", al}, {"beta_deg", be}, {"time_s", ti}};
    const bool launch = !q.takeoffs.empty() && q.takeoffs.front().has_last_contact;
    if (launch) takeoffs["last_contact"] = launch_to_json(q.takeoffs);
    rates.push_back({{"u_star_m_s", q.u_star_m_s},
                     {"rate_per_m2_s", q.rate_per_m2_s},
                     {"rate_sigma_per_m2_s", q.rate_sigma_per_m2_s},
                     {"count_in_window", q.count_in_window},
                     {"window_start_s", q.window_start_s},
                     {"window_end_s", q.window_end_s},
                     {"steady", q.steady},
                     {"ended_eroded", q.ended_eroded},
                     {"t_first_s", q.t_first_s},
                     {"takeoffs", takeoffs}});
  }
  json out = case_json_fields(r, rates);
  out["takeoff_criterion_height_d"] = r.takeoff_criterion_height_d;
  if (!r.probes.empty()) out["threshold"]["probes"] = probes_to_json(r.probes);
  return out;
}

namespace {

json case_json_fields(const CaseResult& r, const json& rates) {
  return json{{"id", r.id},
              {"bed_key", r.bed_key},
              {"material", r.material},
              {"density_kg_m3", r.density_kg_m3},
              {"diameter_m", r.diameter_m},
              {"cohesion_G", r.cohesion_G},
              {"repeat", r.repeat},
              {"bed_seed", r.bed_seed},
              {"run_seed", r.run_seed},
              {"threshold", {{"found", r.threshold_found},
                             {"u_star_t_m_s", r.u_star_t_m_s},
                             {"bracket_lo_m_s", r.bracket_lo_m_s},
                             {"bracket_hi_m_s", r.bracket_hi_m_s},
                             {"t_crit_s", r.t_crit_s},
                             {"guess_m_s", r.threshold_guess_m_s},
                             {"note", r.threshold_note}}},
              {"bed", {{"porosity", r.porosity}, {"h_bed_m", r.h_bed_m}, {"grains", r.grains},
                       {"from_cache", r.bed_from_cache}}},
              {"rates", rates},
              {"cost", {{"wall_s", r.wall_s},
                        {"particle_steps", r.particle_steps},
                        {"bed_wall_s", r.bed_wall_s},
                        {"threshold_wall_s", r.threshold_wall_s},
                        {"rates_wall_s", r.rates_wall_s},
                        {"cpu_s", r.cpu_s},
                        {"bed_cpu_s", r.bed_cpu_s},
                        {"threshold_cpu_s", r.threshold_cpu_s},
                        {"rates_cpu_s", r.rates_cpu_s},
                        {"bed_particle_steps", r.bed_particle_steps},
                        {"threshold_particle_steps", r.threshold_particle_steps},
                        {"rates_particle_steps", r.rates_particle_steps},
                        {"threshold_probes", r.threshold_probes},
                        {"threshold_probes_at_rest", r.threshold_probes_at_rest},
                        {"runner", r.runner}}}};
}

}  // namespace

CaseResult case_result_from_json(const json& j) {
  CaseResult r;
  const std::string w = "case result";
  r.id = field<std::string>(j, "id", w);
  const std::string wi = "case result " + r.id;
  r.bed_key = field<std::string>(j, "bed_key", wi);
  r.material = field<std::string>(j, "material", wi);
  r.density_kg_m3 = field<double>(j, "density_kg_m3", wi);
  r.diameter_m = field<double>(j, "diameter_m", wi);
  r.cohesion_G = field<double>(j, "cohesion_G", wi);
  r.repeat = field<int>(j, "repeat", wi);
  r.bed_seed = field<std::uint64_t>(j, "bed_seed", wi);
  r.run_seed = field<std::uint64_t>(j, "run_seed", wi);
  const json th = field<json>(j, "threshold", wi);
  r.threshold_found = field<bool>(th, "found", wi + " threshold");
  r.u_star_t_m_s = field<double>(th, "u_star_t_m_s", wi + " threshold");
  r.bracket_lo_m_s = field<double>(th, "bracket_lo_m_s", wi + " threshold");
  r.bracket_hi_m_s = field<double>(th, "bracket_hi_m_s", wi + " threshold");
  r.t_crit_s = field<double>(th, "t_crit_s", wi + " threshold");
  r.threshold_note = field<std::string>(th, "note", wi + " threshold");
  r.threshold_guess_m_s = th.value("guess_m_s", 0.0);
  if (th.contains("probes")) {
    if (!th["probes"].is_array()) throw std::invalid_argument(wi + " threshold: \"probes\" must be an array");
    for (const json& q : th["probes"]) r.probes.push_back(probe_from_json(q, wi + " threshold probes[]"));
  }
  r.takeoff_criterion_height_d = j.value("takeoff_criterion_height_d", 1.0);
  const json bed = field<json>(j, "bed", wi);
  r.porosity = field<double>(bed, "porosity", wi + " bed");
  r.h_bed_m = field<double>(bed, "h_bed_m", wi + " bed");
  r.grains = field<std::int64_t>(bed, "grains", wi + " bed");
  r.bed_from_cache = field<bool>(bed, "from_cache", wi + " bed");
  const json rates = field<json>(j, "rates", wi);
  if (!rates.is_array()) throw std::invalid_argument(wi + ": \"rates\" must be an array");
  for (const json& q : rates) r.rates.push_back(rate_from_json(q, wi + " rates[]"));
  const json cost = field<json>(j, "cost", wi);
  r.wall_s = field<double>(cost, "wall_s", wi + " cost");
  r.particle_steps = field<double>(cost, "particle_steps", wi + " cost");
  r.runner = field<std::string>(cost, "runner", wi + " cost");
  r.bed_wall_s = cost.value("bed_wall_s", 0.0);
  r.threshold_wall_s = cost.value("threshold_wall_s", 0.0);
  r.rates_wall_s = cost.value("rates_wall_s", 0.0);
  r.cpu_s = cost.value("cpu_s", 0.0);
  r.bed_cpu_s = cost.value("bed_cpu_s", 0.0);
  r.threshold_cpu_s = cost.value("threshold_cpu_s", 0.0);
  r.rates_cpu_s = cost.value("rates_cpu_s", 0.0);
  r.bed_particle_steps = cost.value("bed_particle_steps", 0.0);
  r.threshold_particle_steps = cost.value("threshold_particle_steps", 0.0);
  r.rates_particle_steps = cost.value("rates_particle_steps", 0.0);
  r.threshold_probes = cost.value("threshold_probes", 0);
  r.threshold_probes_at_rest = cost.value("threshold_probes_at_rest", 0);
  return r;
}

fit::BedRecord to_bed_record(const CaseResult& r) {
  fit::BedRecord b;
  b.material = r.material;
  b.diameter_m = r.diameter_m;
  b.density_kg_m3 = r.density_kg_m3;
  b.cohesion_G = r.cohesion_G;
  b.repeat = r.repeat;
  b.bed_key = r.bed_key;
  b.threshold_found = r.threshold_found;
  b.u_star_t_m_s = r.u_star_t_m_s;
  b.t_crit_s = r.t_crit_s;
  for (const RateRecord& q : r.rates) {
    fit::RatePoint p;
    p.u_star_m_s = q.u_star_m_s;
    p.rate_per_m2_s = q.rate_per_m2_s;
    p.rate_sigma_per_m2_s = q.rate_sigma_per_m2_s;
    p.events = q.takeoffs.size();
    p.steady = q.steady;
    for (const TakeoffRecord& t : q.takeoffs)
      p.takeoffs.push_back({t.speed_m_s, t.alpha_deg * common::kRadPerDegree, t.beta_deg * common::kRadPerDegree});
    b.rates.push_back(std::move(p));
  }
  return b;
}

CaseResult result_skeleton(const CaseSpec& s) {
  CaseResult r;
  r.id = s.id;
  r.bed_key = s.bed_key;
  r.material = s.material.name;
  r.density_kg_m3 = s.material.density_kg_m3;
  r.diameter_m = s.diameter_m;
  r.cohesion_G = s.cohesion_G;
  r.repeat = s.repeat;
  r.bed_seed = s.bed_seed;
  r.run_seed = s.run_seed;
  return r;
}

}  // namespace entrain::cal
