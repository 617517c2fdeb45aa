// JSON scene parsing and validation for the DEM engine. Every function takes the JSON value and
// the JSON pointer at which it sits (for messages such as
// "/material/friction: must be in [0, 10], got -1"); unknown keys are errors naming the key.
// Physical fields are checked against the project's one range per field
// (common/field_ranges.hpp). The parts (material, box, effects, time step, generator) and the
// field readers (dem/scene/json_fields.hpp) are exposed for other commands (entrain-experiment)
// that embed them in their own scene files.
//
// Scene layout (all keys optional unless marked):
// {
//   "material":  {"density_kg_m3", "youngs_modulus_Pa", "stiffness_ratio", "friction",
//                 "damping_normal", "damping_tangential"},
//   "box":       {"lo_m": [x,y,z], "hi_m": [x,y,z] (required),
//                 "x": "periodic"|"wall"|"reflect"|"open" (both faces), "y": ...,
//                 "x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi": per face},
//   "effects":   {"gravity", "rotation", "friction", "bonds", "external_forces"} (booleans),
//   "gravity_m_s2": [gx, gy, gz],
//   "time_step": {"fraction" | "dt_s", "force"},
//   "skin_m", "threads",
//   "bonds":     {"strength_N" | "strength_G" (multiples of the weight of the lightest grain),
//                 "form_at_step" (bond all contacts when the run reaches this step)},
//   "grains":    [{"radius_m" | "diameter_m", "position_m", "velocity_m_s",
//                  "angular_velocity_rad_s", "frozen", "id"}],
//   "generator": {"kind": "random"|"lattice", "count", "diameter_m" | "diameter_range_m",
//                 "region_lo_m", "region_hi_m", "seed", "spacing_m", "jitter_m",
//                 "velocity_m_s"},
//   "duration":  {"steps" | "time_s", "timed_steps" (the last N steps are timed separately)},
//   "outputs":   {"directory", "vtk_every_steps", "vtk_lines": "contacts"|"bonds"|"none",
//                 "summary_every_steps", "summary_csv", "summary_json", "state_file",
//                 "state_every_steps", "progress"}
// }
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/core/config.hpp"
#include "dem/core/engine.hpp"
#include "dem/scene/generator.hpp"
#include "dem/scene/json_fields.hpp"

namespace entrain::dem {

Material parse_material(const nlohmann::json& j, const std::string& pointer);
Box parse_box(const nlohmann::json& j, const std::string& pointer);
Effects parse_effects(const nlohmann::json& j, const std::string& pointer);
TimeStepRule parse_time_step(const nlohmann::json& j, const std::string& pointer);

struct BondSetup {
  bool enabled = false;
  double strength_N = 0.0;   ///< resolved F_Phi
  double strength_G = -1.0;  ///< as given, or -1 when given in N
  std::int64_t form_at_step = 0;
};

struct Duration {
  std::int64_t steps = 0;        ///< resolved once dt is known (time_s / dt rounded up)
  double time_s = 0.0;           ///< as given, or 0
  std::int64_t timed_steps = 0;  ///< the last timed_steps are timed separately (benchmarks)
};

struct Outputs {
  std::string directory = ".";
  std::int64_t vtk_every_steps = 0;  ///< 0 = none
  enum class Lines { contacts, bonds, none } vtk_lines = Lines::contacts;
  std::int64_t summary_every_steps = 0;
  std::string summary_csv;   ///< empty = none
  std::string summary_json;  ///< empty = none; written at the end
  std::string state_file;    ///< empty = none; written at the end (and every state_every_steps)
  std::int64_t state_every_steps = 0;
  bool progress = true;
};

struct Scene {
  EngineConfig engine;
  std::vector<GrainInit> grains;  ///< explicit plus generated grains
  BondSetup bonds;
  Duration duration;
  Outputs outputs;
};

/// Whole scene; throws ConfigError naming the field.
Scene parse_scene(const nlohmann::json& j);
/// Reads and parses a scene file (ConfigError for unreadable files or bad JSON, with position).
Scene load_scene(const std::string& path);

/// Builds an engine with the scene's grains (bond strength resolved from strength_G).
Engine make_engine(const Scene& s);

}  // namespace entrain::dem
