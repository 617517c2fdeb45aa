#include "dem/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "common/constants.hpp"
#include "common/field_ranges.hpp"
#include "common/json_fields.hpp"
#include "dem/core/error.hpp"

namespace entrain::dem {

using nlohmann::json;
namespace ranges = common::ranges;

namespace {

/// A grain given by its radius: half the allowed diameters.
constexpr common::Range kGrainRadius_m{0.5 * ranges::kDiameter_m.lo, 0.5 * ranges::kDiameter_m.hi,
                                       ranges::kDiameter_m.lo_closed, ranges::kDiameter_m.hi_closed};
constexpr std::int64_t kMaxSteps = std::int64_t{1} << 50;
constexpr std::int64_t kMaxInt = std::numeric_limits<std::int64_t>::max();
constexpr common::Range kDuration_s = common::Range::closed(0.0, 1e6);

Boundary parse_boundary(const json& obj, const std::string& pointer, const std::string& key,
                        Boundary def) {
  constexpr Boundary kinds[] = {Boundary::periodic, Boundary::wall, Boundary::reflect, Boundary::open};
  const int i = get_choice(obj, pointer, key, -1, {"periodic", "wall", "reflect", "open"});
  return i < 0 ? def : kinds[i];
}

/// Wraps a ConfigError from validate_config with the scene's pointer.
void validate_in(const EngineConfig& c, const std::string& where) {
  try {
    validate_config(c);
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  }
}

/// Everything of the engine's configuration but the bond strength (make_engine resolves it).
EngineConfig parse_engine_config(const json& j) {
  EngineConfig c;
  if (j.contains("material")) c.material = parse_material(j["material"], "/material");
  c.box = parse_box(required(j, "", "box", "an object with lo_m and hi_m"), "/box");
  if (j.contains("effects")) c.effects = parse_effects(j["effects"], "/effects");
  c.gravity_m_s2 = get_vec3(j, "", "gravity_m_s2", c.gravity_m_s2);
  if (norm(c.gravity_m_s2) > config_ranges::kMaxGravity_m_s2)
    throw ConfigError("/gravity_m_s2: magnitude must be <= " +
                      common::format_number(config_ranges::kMaxGravity_m_s2));
  if (j.contains("time_step")) c.time_step = parse_time_step(j["time_step"], "/time_step");
  c.skin_m = get_number(j, "", "skin_m", 0.0, config_ranges::kSkin_m, "m");
  c.threads = static_cast<int>(get_int(j, "", "threads", 1, 0, config_ranges::kMaxThreads));
  return c;
}

/// The /bonds section, which the bonds effect needs and only it allows.
BondSetup parse_bonds(const json& j, const Effects& effects) {
  BondSetup bonds;
  if (!j.contains("bonds")) {
    if (effects.bonds) throw ConfigError("/effects/bonds: true needs a /bonds section with the strength");
    return bonds;
  }
  const json& b = j["bonds"];
  const std::string p = "/bonds";
  check_keys(b, p, {"strength_N", "strength_G", "form_at_step"});
  if (b.contains("strength_N") == b.contains("strength_G"))
    throw ConfigError("/bonds: give exactly one of strength_N, strength_G");
  bonds.enabled = true;
  bonds.strength_N = get_number(b, p, "strength_N", 0.0, config_ranges::kBondStrength_N, "N");
  if (b.contains("strength_G"))
    bonds.strength_G = get_number(b, p, "strength_G", 0.0, ranges::kBondStrength_G, "grain weights");
  bonds.form_at_step = get_int(b, p, "form_at_step", 0, 0, kMaxInt);
  if (!effects.bonds) throw ConfigError("/bonds: needs /effects/bonds = true");
  return bonds;
}

GrainInit parse_grain(const json& g, const std::string& p) {
  check_keys(g, p, {"radius_m", "diameter_m", "position_m", "velocity_m_s", "angular_velocity_rad_s",
                    "frozen", "id"});
  GrainInit gi;
  if (g.contains("radius_m") == g.contains("diameter_m"))
    throw ConfigError(p + ": give exactly one of radius_m, diameter_m");
  gi.radius_m = g.contains("radius_m") ? get_number(g, p, "radius_m", 0.0, kGrainRadius_m, "m")
                                       : 0.5 * get_number(g, p, "diameter_m", 0.0, ranges::kDiameter_m, "m");
  required(g, p, "position_m", "[x, y, z] in m");
  gi.position_m = get_vec3(g, p, "position_m", {});
  gi.velocity_m_s = get_vec3(g, p, "velocity_m_s", {});
  gi.angular_velocity_rad_s = get_vec3(g, p, "angular_velocity_rad_s", {});
  gi.frozen = get_bool(g, p, "frozen", false);
  gi.id = static_cast<std::uint64_t>(get_int(g, p, "id", 0, 0, kMaxInt));
  return gi;
}

/// The explicit grains, then the generated ones; at least one.
std::vector<GrainInit> scene_grains(const json& j) {
  std::vector<GrainInit> grains;
  if (j.contains("grains")) {
    const json& g = j["grains"];
    if (!g.is_array())
      throw ConfigError(std::string("/grains: expected an array, found ") + common::json_type_name(g));
    for (std::size_t k = 0; k < g.size(); ++k)
      grains.push_back(parse_grain(g[k], "/grains/" + std::to_string(k)));
  }
  if (j.contains("generator")) {
    const auto gen = generate_grains(parse_generator(j["generator"], "/generator"));
    grains.insert(grains.end(), gen.begin(), gen.end());
  }
  if (grains.empty()) throw ConfigError("/grains: the scene has no grains (give grains or a generator)");
  return grains;
}

Duration parse_duration(const json& d, const std::string& p) {
  check_keys(d, p, {"steps", "time_s", "timed_steps"});
  if (d.contains("steps") == d.contains("time_s"))
    throw ConfigError(p + ": give exactly one of steps, time_s");
  Duration out;
  out.steps = get_int(d, p, "steps", 0, 0, kMaxSteps);
  out.time_s = get_number(d, p, "time_s", 0.0, kDuration_s, "s");
  out.timed_steps = get_int(d, p, "timed_steps", 0, 0, kMaxSteps);
  return out;
}

Outputs parse_outputs(const json& o, const std::string& p) {
  check_keys(o, p, {"directory", "vtk_every_steps", "vtk_lines", "summary_every_steps", "summary_csv",
                    "summary_json", "state_file", "state_every_steps", "progress"});
  constexpr Outputs::Lines lines[] = {Outputs::Lines::contacts, Outputs::Lines::bonds, Outputs::Lines::none};
  Outputs out;
  out.directory = get_string(o, p, "directory", out.directory);
  out.vtk_every_steps = get_int(o, p, "vtk_every_steps", 0, 0, kMaxSteps);
  out.vtk_lines = lines[get_choice(o, p, "vtk_lines", 0, {"contacts", "bonds", "none"})];
  out.summary_every_steps = get_int(o, p, "summary_every_steps", 0, 0, kMaxSteps);
  out.summary_csv = get_string(o, p, "summary_csv", "");
  out.summary_json = get_string(o, p, "summary_json", "");
  out.state_file = get_string(o, p, "state_file", "");
  out.state_every_steps = get_int(o, p, "state_every_steps", 0, 0, kMaxSteps);
  out.progress = get_bool(o, p, "progress", true);
  return out;
}

}  // namespace

Material parse_material(const json& j, const std::string& pointer) {
  check_keys(j, pointer,
             {"density_kg_m3", "youngs_modulus_Pa", "stiffness_ratio", "friction", "damping_normal",
              "damping_tangential"});
  Material m;
  m.density_kg_m3 =
      get_number(j, pointer, "density_kg_m3", m.density_kg_m3, ranges::kDensity_kg_m3, "kg/m^3");
  m.youngs_modulus_Pa =
      get_number(j, pointer, "youngs_modulus_Pa", m.youngs_modulus_Pa, ranges::kYoungsModulus_Pa, "Pa");
  m.stiffness_ratio = get_number(j, pointer, "stiffness_ratio", m.stiffness_ratio, ranges::kStiffnessRatio);
  m.friction = get_number(j, pointer, "friction", m.friction, ranges::kFriction);
  m.damping_normal = get_number(j, pointer, "damping_normal", m.damping_normal, ranges::kDampingRatio);
  m.damping_tangential =
      get_number(j, pointer, "damping_tangential", m.damping_tangential, ranges::kDampingRatio);
  return m;
}

Box parse_box(const json& j, const std::string& pointer) {
  check_keys(j, pointer, {"lo_m", "hi_m", "x", "y", "x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"});
  const std::string at_hi = common::child_pointer(pointer, "hi_m");
  required(j, pointer, "hi_m", "[x, y, z] in m");
  Box b;
  b.lo = get_vec3(j, pointer, "lo_m", {0.0, 0.0, 0.0});
  b.hi = get_vec3(j, pointer, "hi_m", b.hi);
  const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      throw ConfigError(at_hi + ": each component must exceed lo_m's (axis " + std::string(1, "xyz"[a]) +
                        ": " + common::format_number(hi[a]) + " <= " + common::format_number(lo[a]) + ")");
  const Boundary bx = parse_boundary(j, pointer, "x", Boundary::periodic);
  const Boundary by = parse_boundary(j, pointer, "y", Boundary::periodic);
  b.x_lo = parse_boundary(j, pointer, "x_lo", bx);
  b.x_hi = parse_boundary(j, pointer, "x_hi", bx);
  b.y_lo = parse_boundary(j, pointer, "y_lo", by);
  b.y_hi = parse_boundary(j, pointer, "y_hi", by);
  b.z_lo = parse_boundary(j, pointer, "z_lo", Boundary::wall);
  b.z_hi = parse_boundary(j, pointer, "z_hi", Boundary::reflect);
  if ((b.x_lo == Boundary::periodic) != (b.x_hi == Boundary::periodic))
    throw ConfigError(common::child_pointer(pointer, "x_lo") + ": periodic must be set on both x faces");
  if ((b.y_lo == Boundary::periodic) != (b.y_hi == Boundary::periodic))
    throw ConfigError(common::child_pointer(pointer, "y_lo") + ": periodic must be set on both y faces");
  if (b.z_lo == Boundary::periodic)
    throw ConfigError(common::child_pointer(pointer, "z_lo") + ": periodic is allowed in x and y only");
  if (b.z_hi == Boundary::periodic)
    throw ConfigError(common::child_pointer(pointer, "z_hi") + ": periodic is allowed in x and y only");
  return b;
}

Effects parse_effects(const json& j, const std::string& pointer) {
  check_keys(j, pointer, {"gravity", "rotation", "friction", "bonds", "external_forces"});
  Effects e;
  e.gravity = get_bool(j, pointer, "gravity", e.gravity);
  e.rotation = get_bool(j, pointer, "rotation", e.rotation);
  e.friction = get_bool(j, pointer, "friction", e.friction);
  e.bonds = get_bool(j, pointer, "bonds", e.bonds);
  e.external_forces = get_bool(j, pointer, "external_forces", e.external_forces);
  return e;
}

TimeStepRule parse_time_step(const json& j, const std::string& pointer) {
  check_keys(j, pointer, {"fraction", "dt_s", "force"});
  TimeStepRule r;
  if (j.contains("fraction") && j.contains("dt_s"))
    throw ConfigError(pointer + ": give either fraction or dt_s, not both");
  r.force = get_bool(j, pointer, "force", false);
  r.fraction = get_number(j, pointer, "fraction", r.fraction,
                          r.force ? config_ranges::kForcedTimeStepFraction : config_ranges::kTimeStepFraction,
                          "of the contact time");
  r.dt_s = get_number(j, pointer, "dt_s", 0.0, config_ranges::kTimeStep_s, "s");
  return r;
}

Scene parse_scene(const json& j) {
  check_keys(j, "",
             {"material", "box", "effects", "gravity_m_s2", "time_step", "skin_m", "threads", "bonds",
              "grains", "generator", "duration", "outputs", "description"});
  Scene s;
  s.engine = parse_engine_config(j);
  s.bonds = parse_bonds(j, s.engine.effects);
  s.grains = scene_grains(j);
  s.duration = parse_duration(required(j, "", "duration", "an object with steps or time_s"), "/duration");
  if (j.contains("outputs")) s.outputs = parse_outputs(j["outputs"], "/outputs");
  validate_in(s.engine, "scene");
  return s;
}

Scene load_scene(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ConfigError("cannot open scene file " + path);
  json j;
  try {
    j = json::parse(f);
  } catch (const json::parse_error& e) {
    throw ConfigError(path + ": invalid JSON: " + e.what());
  }
  try {
    return parse_scene(j);
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

Engine make_engine(const Scene& s) {
  EngineConfig c = s.engine;
  if (s.bonds.enabled) {
    if (s.bonds.strength_G >= 0.0) {
      // G = m g of the lightest grain (seed: F_Phi in units of the grain weight).
      double rmin = std::numeric_limits<double>::infinity();
      for (const auto& g : s.grains) rmin = std::min(rmin, g.radius_m);
      const double m = common::sphere_mass_kg(c.material.density_kg_m3, 2.0 * rmin);
      const double g = norm(c.gravity_m_s2) > 0.0 ? norm(c.gravity_m_s2) : common::kGravity_m_s2;
      c.bond_strength_N = s.bonds.strength_G * m * g;
    } else {
      c.bond_strength_N = s.bonds.strength_N;
    }
  }
  Engine e(c);
  for (const auto& g : s.grains) e.add_grain(g);
  return e;
}

}  // namespace entrain::dem
