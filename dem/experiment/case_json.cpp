#include "dem/experiment/case_json.hpp"

#include <fstream>

#include "dem/core/error.hpp"
#include "dem/scene/scene.hpp"

namespace entrain::dem::experiment {

using nlohmann::json;

namespace {

std::vector<double> number_array(const json& obj, const std::string& ptr, const std::string& key) {
  if (!obj.contains(key)) return {};
  const json& a = obj[key];
  if (!a.is_array()) throw ConfigError(ptr + "/" + key + ": must be an array of numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number())
      throw ConfigError(ptr + "/" + key + "/" + std::to_string(i) + ": must be a number");
    v.push_back(a[i].get<double>());
  }
  return v;
}

void parse_case(const json& c, CaseSpec& s) {
  const std::string P = "/case";
  check_keys(c, P, {"material", "bed", "air", "wind", "effects", "windows", "frozen_depth_d",
                    "refreeze_every_steps", "threads"});
  if (c.contains("material")) {
    const json& m = c["material"];
    const std::string p = P + "/material";
    check_keys(m, p, {"density_kg_m3", "diameter_m", "youngs_modulus_Pa", "stiffness_ratio",
                      "friction", "damping_normal", "damping_tangential", "bond_strength_G"});
    s.density_kg_m3 = get_number(m, p, "density_kg_m3", s.density_kg_m3, 1e-3, 1e5);
    s.diameter_m = get_number(m, p, "diameter_m", s.diameter_m, 1e-7, 0.1);
    s.youngs_modulus_Pa = get_number(m, p, "youngs_modulus_Pa", s.youngs_modulus_Pa, 1.0, 1e12);
    s.stiffness_ratio = get_number(m, p, "stiffness_ratio", s.stiffness_ratio, 1.0, 100.0);
    s.friction = get_number(m, p, "friction", s.friction, 0.0, 10.0);
    s.damping_normal = get_number(m, p, "damping_normal", s.damping_normal, 0.0, 0.999);
    s.damping_tangential = get_number(m, p, "damping_tangential", s.damping_tangential, 0.0, 0.999);
    s.bond_strength_G = get_number(m, p, "bond_strength_G", s.bond_strength_G, 0.0, 1000.0);
  }
  if (c.contains("bed")) {
    const json& b = c["bed"];
    const std::string p = P + "/bed";
    check_keys(b, p, {"box_d", "grain_count", "seed", "h0_rule", "h0_d", "insert_height_d",
                      "dt_fraction"});
    const Vec3 box = get_vec3(b, p, "box_d", {s.box_x_d, s.box_y_d, s.box_z_d});
    s.box_x_d = box.x;
    s.box_y_d = box.y;
    s.box_z_d = box.z;
    s.grain_count = static_cast<std::int64_t>(
        get_number(b, p, "grain_count", static_cast<double>(s.grain_count), 1.0, 1e7));
    s.bed_seed = static_cast<std::uint64_t>(
        get_number(b, p, "seed", static_cast<double>(s.bed_seed), 0.0, 9.007e15));
    if (b.contains("h0_rule")) {
      const std::string r = b["h0_rule"].is_string() ? b["h0_rule"].get<std::string>() : "";
      if (r == "from_bed") s.h0_rule = bed::H0Rule::from_bed;
      else if (r == "fixed") s.h0_rule = bed::H0Rule::fixed;
      else throw ConfigError(p + "/h0_rule: must be \"from_bed\" or \"fixed\"");
    }
    s.h0_d = get_number(b, p, "h0_d", s.h0_d, 1.0, 1000.0);
    s.insert_height_d = get_number(b, p, "insert_height_d", s.insert_height_d, 0.0, 1000.0);
    s.dt_fraction = get_number(b, p, "dt_fraction", s.dt_fraction, 1e-6, 0.2);
  }
  if (c.contains("air")) {
    const json& a = c["air"];
    const std::string p = P + "/air";
    check_keys(a, p, {"density_kg_m3", "kinematic_viscosity_m2_s"});
    s.air.density_kg_m3 = get_number(a, p, "density_kg_m3", s.air.density_kg_m3, 1e-6, 1e4);
    s.air.kinematic_viscosity_m2_s =
        get_number(a, p, "kinematic_viscosity_m2_s", s.air.kinematic_viscosity_m2_s, 1e-9, 1.0);
  }
  if (c.contains("wind")) {
    const json& w = c["wind"];
    const std::string p = P + "/wind";
    check_keys(w, p, {"kappa", "z0_d", "table"});
    s.kappa = get_number(w, p, "kappa", s.kappa, 1e-3, 2.0);
    s.z0_d = get_number(w, p, "z0_d", s.z0_d, 1e-6, 10.0);
    if (w.contains("table")) {
      const json& t = w["table"];
      const std::string pt = p + "/table";
      check_keys(t, pt, {"z_m", "u_m_s", "u_star_m_s"});
      s.wind_table_z_m = number_array(t, pt, "z_m");
      s.wind_table_u_m_s = number_array(t, pt, "u_m_s");
      if (!t.contains("u_star_m_s"))
        throw ConfigError(pt + "/u_star_m_s: required (the u* the table was given at)");
      s.table_u_star_m_s = get_number(t, pt, "u_star_m_s", 0.0, 1e-6, 100.0);
      try {
        fluid::WindProfile::table(s.wind_table_z_m, s.wind_table_u_m_s);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(pt + ": " + e.what());
      }
    }
  }
  if (c.contains("effects")) {
    const json& e = c["effects"];
    const std::string p = P + "/effects";
    check_keys(e, p, {"lift", "lift_coefficient", "shading", "shading_slope"});
    s.aero.lift = get_bool(e, p, "lift", s.aero.lift);
    s.aero.lift_coefficient = get_number(e, p, "lift_coefficient", s.aero.lift_coefficient, 0.0, 10.0);
    s.aero.shading = get_bool(e, p, "shading", s.aero.shading);
    s.aero.shading_slope = get_number(e, p, "shading_slope", s.aero.shading_slope, 1e-6, 100.0);
  }
  if (c.contains("windows")) {
    const json& w = c["windows"];
    const std::string p = P + "/windows";
    check_keys(w, p, {"threshold_s", "rate_duration_s", "rate_transient_s", "rate_blocks",
                      "rate_max_erosion_d"});
    s.threshold_window_s = get_number(w, p, "threshold_s", s.threshold_window_s, 1e-6, 100.0);
    s.rate_duration_s = get_number(w, p, "rate_duration_s", s.rate_duration_s, 1e-6, 100.0);
    s.rate_transient_s = get_number(w, p, "rate_transient_s", s.rate_transient_s, 0.0, 100.0);
    s.rate_blocks = static_cast<int>(get_number(w, p, "rate_blocks", s.rate_blocks, 2, 100));
    s.rate_max_erosion_d = get_number(w, p, "rate_max_erosion_d", s.rate_max_erosion_d, 0.0, 1000.0);
  }
  s.frozen_depth_d = get_number(c, P, "frozen_depth_d", s.frozen_depth_d, 0.0, 1000.0);
  s.refreeze_every_steps = static_cast<std::int64_t>(get_number(
      c, P, "refreeze_every_steps", static_cast<double>(s.refreeze_every_steps), 1.0, 1e9));
  s.threads = static_cast<int>(get_number(c, P, "threads", s.threads, 0, 1024));
}

}  // namespace

ExperimentScene parse_experiment_scene(const json& j) {
  ExperimentScene x;
  check_keys(j, "", {"case", "cache_dir", "threshold", "rate", "outputs"});
  if (j.contains("case")) parse_case(j["case"], x.spec);
  if (j.contains("cache_dir")) {
    if (!j["cache_dir"].is_string()) throw ConfigError("/cache_dir: must be a string");
    x.cache_dir = j["cache_dir"].get<std::string>();
  }
  if (j.contains("threshold")) {
    const json& t = j["threshold"];
    const std::string p = "/threshold";
    check_keys(t, p, {"enabled", "u_star_guess_m_s", "growth", "relative_tolerance", "max_probes"});
    x.threshold = get_bool(t, p, "enabled", true);
    x.search.u_star_guess_m_s = get_number(t, p, "u_star_guess_m_s", 0.0, 0.0, 100.0);
    x.search.growth = get_number(t, p, "growth", x.search.growth, 1.0001, 10.0);
    x.search.relative_tolerance =
        get_number(t, p, "relative_tolerance", x.search.relative_tolerance, 1e-6, 0.99);
    x.search.max_probes = static_cast<int>(get_number(t, p, "max_probes", x.search.max_probes, 2, 1000));
  }
  if (j.contains("rate")) {
    const json& r = j["rate"];
    check_keys(r, "/rate", {"u_star_m_s"});
    x.rate_u_star_m_s = number_array(r, "/rate", "u_star_m_s");
    for (std::size_t i = 0; i < x.rate_u_star_m_s.size(); ++i)
      if (!(x.rate_u_star_m_s[i] >= 0.0 && x.rate_u_star_m_s[i] <= 100.0))
        throw ConfigError("/rate/u_star_m_s/" + std::to_string(i) + ": must be in [0, 100]");
  }
  if (j.contains("outputs")) {
    const json& o = j["outputs"];
    const std::string p = "/outputs";
    check_keys(o, p, {"directory", "trajectory_sample", "trajectory_every_steps", "progress"});
    if (o.contains("directory")) {
      if (!o["directory"].is_string()) throw ConfigError("/outputs/directory: must be a string");
      x.output_dir = o["directory"].get<std::string>();
    }
    x.spec.trajectory_sample =
        static_cast<int>(get_number(o, p, "trajectory_sample", 0, 0, 100000));
    x.spec.trajectory_every_steps = static_cast<std::int64_t>(
        get_number(o, p, "trajectory_every_steps", 20, 1, 1e9));
    x.progress = get_bool(o, p, "progress", true);
  }
  x.spec.trajectory_dir = x.output_dir;
  try {
    validate_case_spec(x.spec);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("/case: ") + e.what());
  }
  return x;
}

ExperimentScene load_experiment_scene(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ConfigError("cannot read scene file " + path);
  json j;
  try {
    f >> j;
  } catch (const json::parse_error& e) {
    throw ConfigError(path + ": invalid JSON: " + e.what());
  }
  return parse_experiment_scene(j);
}

json to_json(const TakeoffEvent& e) {
  return {{"grain_id", e.grain_id},
          {"time_s", e.time_s},
          {"position_m", {e.position_m.x, e.position_m.y, e.position_m.z}},
          {"velocity_m_s", {e.velocity_m_s.x, e.velocity_m_s.y, e.velocity_m_s.z}},
          {"angular_velocity_rad_s",
           {e.angular_velocity_rad_s.x, e.angular_velocity_rad_s.y, e.angular_velocity_rad_s.z}},
          {"speed_m_s", e.speed_m_s},
          {"alpha_deg", e.alpha_deg},
          {"beta_deg", e.beta_deg},
          {"bonds_broken", e.bonds_broken},
          {"path_length_m", e.path_length_m},
          {"h_bed_m", e.h_bed_m}};
}

json to_json(const bed::BedStats& s) { return bed::stats_to_json(s); }

json to_json(const ThresholdResult& t) {
  json probes = json::array();
  for (const auto& p : t.probes)
    probes.push_back({{"u_star_m_s", p.u_star_m_s},
                      {"entrained", p.entrained},
                      {"first_takeoff_s", p.first_takeoff_s}});
  return {{"u_star_t_m_s", t.u_star_t_m_s}, {"lower_m_s", t.lower_m_s},
          {"upper_m_s", t.upper_m_s},       {"bracket_width_m_s", t.bracket_width_m_s},
          {"t_crit_s", t.t_crit_s},         {"window_s", t.window_s},
          {"converged", t.converged},       {"probes", probes},
          {"steps", t.cost.steps},          {"particle_steps", t.cost.particle_steps},
          {"wall_s", t.cost.wall_s}};
}

json to_json(const RateResult& r) {
  return {{"u_star_m_s", r.u_star_m_s},
          {"rate_per_m2_s", r.rate_per_m2_s},
          {"rate_uncertainty_per_m2_s", r.rate_uncertainty_per_m2_s},
          {"window_start_s", r.window_start_s},
          {"window_end_s", r.window_end_s},
          {"count_in_window", r.count_in_window},
          {"steady", r.steady},
          {"ended_eroded", r.run.ended_eroded},
          {"steadiness_p_value", r.steadiness_p_value},
          {"block_counts", r.block_counts},
          {"t_crit_s", r.t_crit_s},
          {"events", r.run.events.size()},
          {"h_bed_start_m", r.run.h_bed_start_m},
          {"h_bed_end_m", r.run.h_bed_end_m},
          {"grains_start", r.run.grains_start},
          {"grains_end", r.run.grains_end},
          {"frozen_end", r.run.frozen_end},
          {"parked_end", r.run.parked_end},
          {"steps", r.run.cost.steps},
          {"particle_steps", r.run.cost.particle_steps},
          {"wall_s", r.run.cost.wall_s}};
}

void write_events_csv(const std::string& path, const std::vector<TakeoffEvent>& ev) {
  std::ofstream f(path);
  if (!f) throw RuntimeError("cannot write " + path);
  f.precision(10);
  f << "grain_id,time_s,x_m,y_m,z_m,u_m_s,v_m_s,w_m_s,wx_rad_s,wy_rad_s,wz_rad_s,speed_m_s,"
       "alpha_deg,beta_deg,bonds_broken,path_length_m,h_bed_m\n";
  for (const TakeoffEvent& e : ev)
    f << e.grain_id << ',' << e.time_s << ',' << e.position_m.x << ',' << e.position_m.y << ','
      << e.position_m.z << ',' << e.velocity_m_s.x << ',' << e.velocity_m_s.y << ','
      << e.velocity_m_s.z << ',' << e.angular_velocity_rad_s.x << ','
      << e.angular_velocity_rad_s.y << ',' << e.angular_velocity_rad_s.z << ',' << e.speed_m_s
      << ',' << e.alpha_deg << ',' << e.beta_deg << ',' << e.bonds_broken << ','
      << e.path_length_m << ',' << e.h_bed_m << '\n';
  if (!f) throw RuntimeError("write failed for " + path);
}

}  // namespace entrain::dem::experiment
