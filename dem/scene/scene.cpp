#include "dem/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "dem/contact/normal.hpp"
#include "dem/core/error.hpp"

namespace entrain::dem {

using nlohmann::json;

namespace {

std::string at(const std::string& pointer, const std::string& key) { return pointer + "/" + key; }

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::int64_t get_int(const json& obj, const std::string& pointer, const std::string& key,
                     std::int64_t def, std::int64_t lo, std::int64_t hi) {
  if (!obj.contains(key)) return def;
  const json& v = obj[key];
  if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
    throw ConfigError(at(pointer, key) + ": must be an integer");
  const double d = v.get<double>();
  if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
    throw ConfigError(at(pointer, key) + ": must be in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got " + fmt(d));
  return v.get<std::int64_t>();
}

std::string get_string(const json& obj, const std::string& pointer, const std::string& key,
                       const std::string& def) {
  if (!obj.contains(key)) return def;
  if (!obj[key].is_string()) throw ConfigError(at(pointer, key) + ": must be a string");
  return obj[key].get<std::string>();
}

Boundary parse_boundary(const json& obj, const std::string& pointer, const std::string& key,
                        Boundary def) {
  const std::string s = get_string(obj, pointer, key, "");
  if (s.empty()) return def;
  if (s == "periodic") return Boundary::periodic;
  if (s == "wall") return Boundary::wall;
  if (s == "reflect") return Boundary::reflect;
  if (s == "open") return Boundary::open;
  throw ConfigError(at(pointer, key) + ": must be one of periodic, wall, reflect, open; got \"" +
                    s + "\"");
}

/// Wraps a ConfigError from validate_config with the scene's pointer.
void validate_in(const EngineConfig& c, const std::string& where) {
  try {
    validate_config(c);
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  }
}

}  // namespace

void check_keys(const json& obj, const std::string& pointer, const std::vector<std::string>& allowed) {
  if (!obj.is_object()) throw ConfigError((pointer.empty() ? "/" : pointer) + ": must be an object");
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw ConfigError(at(pointer, it.key()) + ": unknown key (allowed: " + list + ")");
  }
}

double get_number(const json& obj, const std::string& pointer, const std::string& key, double def,
                  double lo, double hi) {
  if (!obj.contains(key)) return def;
  const json& v = obj[key];
  if (!v.is_number()) throw ConfigError(at(pointer, key) + ": must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi)
    throw ConfigError(at(pointer, key) + ": must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " +
                      fmt(d));
  return d;
}

bool get_bool(const json& obj, const std::string& pointer, const std::string& key, bool def) {
  if (!obj.contains(key)) return def;
  if (!obj[key].is_boolean()) throw ConfigError(at(pointer, key) + ": must be true or false");
  return obj[key].get<bool>();
}

Vec3 get_vec3(const json& obj, const std::string& pointer, const std::string& key, Vec3 def) {
  if (!obj.contains(key)) return def;
  const json& v = obj[key];
  if (!v.is_array() || v.size() != 3)
    throw ConfigError(at(pointer, key) + ": must be an array of 3 numbers");
  double c[3];
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number()) throw ConfigError(at(pointer, key) + ": must be an array of 3 numbers");
    c[k] = v[k].get<double>();
    if (!std::isfinite(c[k])) throw ConfigError(at(pointer, key) + ": values must be finite");
  }
  return {c[0], c[1], c[2]};
}

Material parse_material(const json& j, const std::string& pointer) {
  check_keys(j, pointer,
             {"density_kg_m3", "youngs_modulus_Pa", "stiffness_ratio", "friction", "damping_normal",
              "damping_tangential"});
  Material m;
  m.density_kg_m3 = get_number(j, pointer, "density_kg_m3", m.density_kg_m3, 1e-3, 1e5);
  m.youngs_modulus_Pa = get_number(j, pointer, "youngs_modulus_Pa", m.youngs_modulus_Pa, 1e-3, 1e12);
  m.stiffness_ratio = get_number(j, pointer, "stiffness_ratio", m.stiffness_ratio, 1.0, 100.0);
  m.friction = get_number(j, pointer, "friction", m.friction, 0.0, 10.0);
  m.damping_normal = get_number(j, pointer, "damping_normal", m.damping_normal, 0.0, 0.99);
  m.damping_tangential = get_number(j, pointer, "damping_tangential", m.damping_tangential, 0.0, 0.99);
  return m;
}

Box parse_box(const json& j, const std::string& pointer) {
  check_keys(j, pointer, {"lo_m", "hi_m", "x", "y", "x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"});
  if (!j.contains("hi_m")) throw ConfigError(at(pointer, "hi_m") + ": required");
  Box b;
  b.lo = get_vec3(j, pointer, "lo_m", {0.0, 0.0, 0.0});
  b.hi = get_vec3(j, pointer, "hi_m", b.hi);
  const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      throw ConfigError(at(pointer, "hi_m") + ": each component must exceed lo_m's (axis " +
                        std::string(1, "xyz"[a]) + ": " + fmt(hi[a]) + " <= " + fmt(lo[a]) + ")");
  const Boundary bx = parse_boundary(j, pointer, "x", Boundary::periodic);
  const Boundary by = parse_boundary(j, pointer, "y", Boundary::periodic);
  b.x_lo = parse_boundary(j, pointer, "x_lo", bx);
  b.x_hi = parse_boundary(j, pointer, "x_hi", bx);
  b.y_lo = parse_boundary(j, pointer, "y_lo", by);
  b.y_hi = parse_boundary(j, pointer, "y_hi", by);
  b.z_lo = parse_boundary(j, pointer, "z_lo", Boundary::wall);
  b.z_hi = parse_boundary(j, pointer, "z_hi", Boundary::reflect);
  if ((b.x_lo == Boundary::periodic) != (b.x_hi == Boundary::periodic))
    throw ConfigError(at(pointer, "x_lo") + ": periodic must be set on both x faces");
  if ((b.y_lo == Boundary::periodic) != (b.y_hi == Boundary::periodic))
    throw ConfigError(at(pointer, "y_lo") + ": periodic must be set on both y faces");
  if (b.z_lo == Boundary::periodic)
    throw ConfigError(at(pointer, "z_lo") + ": periodic is allowed in x and y only");
  if (b.z_hi == Boundary::periodic)
    throw ConfigError(at(pointer, "z_hi") + ": periodic is allowed in x and y only");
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
  const double fmax = r.force ? 1.0 : TimeStepRule::max_fraction;
  r.fraction = get_number(j, pointer, "fraction", r.fraction, 1e-6, fmax);
  r.dt_s = get_number(j, pointer, "dt_s", 0.0, 0.0, 1.0);
  if (j.contains("dt_s") && !(r.dt_s > 0.0)) throw ConfigError(at(pointer, "dt_s") + ": must be > 0");
  return r;
}

GeneratorSpec parse_generator(const json& j, const std::string& pointer) {
  check_keys(j, pointer,
             {"kind", "count", "diameter_m", "diameter_range_m", "region_lo_m", "region_hi_m", "seed",
              "spacing_m", "jitter_m", "velocity_m_s"});
  GeneratorSpec g;
  const std::string kind = get_string(j, pointer, "kind", "random");
  if (kind == "random") g.kind = GeneratorSpec::Kind::random;
  else if (kind == "lattice") g.kind = GeneratorSpec::Kind::lattice;
  else throw ConfigError(at(pointer, "kind") + ": must be random or lattice, got \"" + kind + "\"");
  if (!j.contains("count")) throw ConfigError(at(pointer, "count") + ": required");
  g.count = get_int(j, pointer, "count", 0, 1, 100000000);
  if (j.contains("diameter_m") == j.contains("diameter_range_m"))
    throw ConfigError(pointer + ": give exactly one of diameter_m, diameter_range_m");
  if (j.contains("diameter_m")) {
    g.diameter_min_m = g.diameter_max_m = get_number(j, pointer, "diameter_m", 0.0, 1e-9, 1.0);
    if (!(g.diameter_min_m > 1e-9)) throw ConfigError(at(pointer, "diameter_m") + ": must be > 1e-9");
  } else {
    const json& r = j["diameter_range_m"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
      throw ConfigError(at(pointer, "diameter_range_m") + ": must be [min, max]");
    g.diameter_min_m = r[0].get<double>();
    g.diameter_max_m = r[1].get<double>();
    if (!(g.diameter_min_m > 1e-9) || !(g.diameter_max_m >= g.diameter_min_m) || g.diameter_max_m > 1.0)
      throw ConfigError(at(pointer, "diameter_range_m") + ": need 1e-9 < min <= max <= 1, got [" +
                        fmt(g.diameter_min_m) + ", " + fmt(g.diameter_max_m) + "]");
  }
  if (!j.contains("region_lo_m") || !j.contains("region_hi_m"))
    throw ConfigError(pointer + ": region_lo_m and region_hi_m are required");
  g.region_lo_m = get_vec3(j, pointer, "region_lo_m", {});
  g.region_hi_m = get_vec3(j, pointer, "region_hi_m", {});
  if (!(g.region_hi_m.x > g.region_lo_m.x && g.region_hi_m.y > g.region_lo_m.y &&
        g.region_hi_m.z > g.region_lo_m.z))
    throw ConfigError(at(pointer, "region_hi_m") + ": each component must exceed region_lo_m's");
  g.seed = static_cast<std::uint64_t>(get_int(j, pointer, "seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  g.spacing_m = get_number(j, pointer, "spacing_m", 0.0, 0.0, 1.0);
  g.jitter_m = get_number(j, pointer, "jitter_m", 0.0, 0.0, 1.0);
  g.velocity_m_s = get_vec3(j, pointer, "velocity_m_s", {});
  return g;
}

std::vector<GrainInit> generate_grains(const GeneratorSpec& g) {
  std::vector<GrainInit> out;
  std::mt19937_64 rng(g.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double dmax = g.diameter_max_m;
  auto diameter = [&] {
    return g.diameter_max_m > g.diameter_min_m
               ? g.diameter_min_m + (g.diameter_max_m - g.diameter_min_m) * u01(rng)
               : g.diameter_min_m;
  };
  const Vec3 lo = g.region_lo_m, hi = g.region_hi_m;
  if (g.kind == GeneratorSpec::Kind::lattice) {
    const double a = g.spacing_m > 0.0 ? g.spacing_m : 1.1 * dmax;
    if (a < dmax + 2.0 * g.jitter_m)
      throw ConfigError("generator/spacing_m: must be at least the largest diameter plus twice jitter_m");
    const int nx = static_cast<int>(std::floor((hi.x - lo.x) / a));
    const int ny = static_cast<int>(std::floor((hi.y - lo.y) / a));
    const int nz = static_cast<int>(std::floor((hi.z - lo.z) / a));
    if (static_cast<std::int64_t>(nx) * ny * nz < g.count)
      throw ConfigError("generator/count: the lattice region holds only " +
                        std::to_string(static_cast<std::int64_t>(nx) * ny * nz) + " sites, asked " +
                        std::to_string(g.count));
    for (int k = 0; k < nz && static_cast<std::int64_t>(out.size()) < g.count; ++k)
      for (int jy = 0; jy < ny && static_cast<std::int64_t>(out.size()) < g.count; ++jy)
        for (int i = 0; i < nx && static_cast<std::int64_t>(out.size()) < g.count; ++i) {
          GrainInit gi;
          gi.radius_m = 0.5 * diameter();
          auto jit = [&] { return g.jitter_m * (2.0 * u01(rng) - 1.0); };
          gi.position_m = {lo.x + (i + 0.5) * a + jit(), lo.y + (jy + 0.5) * a + jit(),
                           lo.z + (k + 0.5) * a + jit()};
          gi.velocity_m_s = g.velocity_m_s;
          out.push_back(gi);
        }
    return out;
  }
  // Random sequential insertion, overlap rejection with a cell grid (cell = dmax).
  const double cell = dmax;
  const int nc[3] = {std::max(1, static_cast<int>((hi.x - lo.x) / cell)),
                     std::max(1, static_cast<int>((hi.y - lo.y) / cell)),
                     std::max(1, static_cast<int>((hi.z - lo.z) / cell))};
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(nc[0]) * nc[1] * nc[2]);
  auto cell_of = [&](const Vec3& p, int c[3]) {
    const double q[3] = {(p.x - lo.x) / (hi.x - lo.x) * nc[0], (p.y - lo.y) / (hi.y - lo.y) * nc[1],
                         (p.z - lo.z) / (hi.z - lo.z) * nc[2]};
    for (int a = 0; a < 3; ++a) c[a] = std::min(std::max(static_cast<int>(q[a]), 0), nc[a] - 1);
  };
  const std::int64_t max_tries = 1000 * g.count + 100000;
  std::int64_t tries = 0;
  while (static_cast<std::int64_t>(out.size()) < g.count) {
    if (++tries > max_tries)
      throw ConfigError("generator/count: could place only " + std::to_string(out.size()) + " of " +
                        std::to_string(g.count) + " non-overlapping grains in the region");
    const double r = 0.5 * diameter();
    if (2 * r > hi.x - lo.x || 2 * r > hi.y - lo.y || 2 * r > hi.z - lo.z)
      throw ConfigError("generator/region_hi_m: the region is smaller than a grain");
    const Vec3 p{lo.x + r + (hi.x - lo.x - 2 * r) * u01(rng), lo.y + r + (hi.y - lo.y - 2 * r) * u01(rng),
                 lo.z + r + (hi.z - lo.z - 2 * r) * u01(rng)};
    int c[3];
    cell_of(p, c);
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nc[0] || y >= nc[1] || z >= nc[2]) continue;
          for (std::size_t k : grid[(static_cast<std::size_t>(z) * nc[1] + y) * nc[0] + x]) {
            const Vec3 d = p - out[k].position_m;
            const double rs = r + out[k].radius_m;
            if (dot(d, d) < rs * rs) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) continue;
    GrainInit gi;
    gi.radius_m = r;
    gi.position_m = p;
    gi.velocity_m_s = g.velocity_m_s;
    grid[(static_cast<std::size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0]].push_back(out.size());
    out.push_back(gi);
  }
  return out;
}

Scene parse_scene(const json& j) {
  check_keys(j, "",
             {"material", "box", "effects", "gravity_m_s2", "time_step", "skin_m", "threads", "bonds",
              "grains", "generator", "duration", "outputs", "description"});
  Scene s;
  EngineConfig& c = s.engine;
  if (j.contains("material")) c.material = parse_material(j["material"], "/material");
  if (!j.contains("box")) throw ConfigError("/box: required");
  c.box = parse_box(j["box"], "/box");
  if (j.contains("effects")) c.effects = parse_effects(j["effects"], "/effects");
  c.gravity_m_s2 = get_vec3(j, "", "gravity_m_s2", c.gravity_m_s2);
  if (norm(c.gravity_m_s2) > 1e4) throw ConfigError("/gravity_m_s2: magnitude must be <= 1e4");
  if (j.contains("time_step")) c.time_step = parse_time_step(j["time_step"], "/time_step");
  c.skin_m = get_number(j, "", "skin_m", 0.0, 0.0, 1.0);
  c.threads = static_cast<int>(get_int(j, "", "threads", 1, 0, 1024));

  if (j.contains("bonds")) {
    const json& b = j["bonds"];
    check_keys(b, "/bonds", {"strength_N", "strength_G", "form_at_step"});
    if (b.contains("strength_N") == b.contains("strength_G"))
      throw ConfigError("/bonds: give exactly one of strength_N, strength_G");
    s.bonds.enabled = true;
    s.bonds.strength_N = get_number(b, "/bonds", "strength_N", 0.0, 0.0, 1e6);
    if (b.contains("strength_G")) s.bonds.strength_G = get_number(b, "/bonds", "strength_G", 0.0, 0.0, 1e6);
    s.bonds.form_at_step = get_int(b, "/bonds", "form_at_step", 0, 0, std::numeric_limits<std::int64_t>::max());
    if (!c.effects.bonds) throw ConfigError("/bonds: needs /effects/bonds = true");
  } else if (c.effects.bonds) {
    throw ConfigError("/effects/bonds: true needs a /bonds section with the strength");
  }

  if (j.contains("grains")) {
    const json& g = j["grains"];
    if (!g.is_array()) throw ConfigError("/grains: must be an array");
    for (std::size_t k = 0; k < g.size(); ++k) {
      const std::string p = "/grains/" + std::to_string(k);
      check_keys(g[k], p, {"radius_m", "diameter_m", "position_m", "velocity_m_s",
                           "angular_velocity_rad_s", "frozen", "id"});
      GrainInit gi;
      if (g[k].contains("radius_m") == g[k].contains("diameter_m"))
        throw ConfigError(p + ": give exactly one of radius_m, diameter_m");
      gi.radius_m = g[k].contains("radius_m") ? get_number(g[k], p, "radius_m", 0.0, 1e-9, 0.5)
                                              : 0.5 * get_number(g[k], p, "diameter_m", 0.0, 2e-9, 1.0);
      if (!g[k].contains("position_m")) throw ConfigError(p + "/position_m: required");
      gi.position_m = get_vec3(g[k], p, "position_m", {});
      gi.velocity_m_s = get_vec3(g[k], p, "velocity_m_s", {});
      gi.angular_velocity_rad_s = get_vec3(g[k], p, "angular_velocity_rad_s", {});
      gi.frozen = get_bool(g[k], p, "frozen", false);
      gi.id = static_cast<std::uint64_t>(get_int(g[k], p, "id", 0, 0, std::numeric_limits<std::int64_t>::max()));
      s.grains.push_back(gi);
    }
  }
  if (j.contains("generator")) {
    const auto gen = generate_grains(parse_generator(j["generator"], "/generator"));
    s.grains.insert(s.grains.end(), gen.begin(), gen.end());
  }
  if (s.grains.empty()) throw ConfigError("/grains: the scene has no grains (give grains or a generator)");

  if (!j.contains("duration")) throw ConfigError("/duration: required");
  {
    const json& d = j["duration"];
    check_keys(d, "/duration", {"steps", "time_s", "timed_steps"});
    if (d.contains("steps") == d.contains("time_s"))
      throw ConfigError("/duration: give exactly one of steps, time_s");
    s.duration.steps = get_int(d, "/duration", "steps", 0, 0, std::int64_t{1} << 50);
    s.duration.time_s = get_number(d, "/duration", "time_s", 0.0, 0.0, 1e6);
    s.duration.timed_steps = get_int(d, "/duration", "timed_steps", 0, 0, std::int64_t{1} << 50);
  }
  if (j.contains("outputs")) {
    const json& o = j["outputs"];
    const std::string p = "/outputs";
    check_keys(o, p, {"directory", "vtk_every_steps", "vtk_lines", "summary_every_steps", "summary_csv",
                      "summary_json", "state_file", "state_every_steps", "progress"});
    Outputs& out = s.outputs;
    out.directory = get_string(o, p, "directory", out.directory);
    out.vtk_every_steps = get_int(o, p, "vtk_every_steps", 0, 0, std::int64_t{1} << 50);
    const std::string lines = get_string(o, p, "vtk_lines", "contacts");
    if (lines == "contacts") out.vtk_lines = Outputs::Lines::contacts;
    else if (lines == "bonds") out.vtk_lines = Outputs::Lines::bonds;
    else if (lines == "none") out.vtk_lines = Outputs::Lines::none;
    else throw ConfigError(p + "/vtk_lines: must be contacts, bonds or none, got \"" + lines + "\"");
    out.summary_every_steps = get_int(o, p, "summary_every_steps", 0, 0, std::int64_t{1} << 50);
    out.summary_csv = get_string(o, p, "summary_csv", "");
    out.summary_json = get_string(o, p, "summary_json", "");
    out.state_file = get_string(o, p, "state_file", "");
    out.state_every_steps = get_int(o, p, "state_every_steps", 0, 0, std::int64_t{1} << 50);
    out.progress = get_bool(o, p, "progress", true);
  }
  validate_in(c, "scene");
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
      const double d = 2.0 * rmin;
      const double m = c.material.density_kg_m3 * contact::kPi * d * d * d / 6.0;
      const double g = norm(c.gravity_m_s2) > 0.0 ? norm(c.gravity_m_s2) : 9.8;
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
