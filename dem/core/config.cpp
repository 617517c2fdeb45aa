#include "dem/core/config.hpp"

#include <cmath>
#include <sstream>

#include "common/field_ranges.hpp"
#include "dem/core/error.hpp"

namespace entrain::dem {

namespace {

namespace ranges = common::ranges;

/// common::check_range, its FieldError reported as this library's ConfigError
/// ("material.friction: must be in [0, 10], got -1").
void check(const char* field, double v, const common::Range& r) {
  try {
    common::check_range(field, v, r);
  } catch (const common::FieldError& e) {
    throw ConfigError(e.what());
  }
}

void validate_material(const Material& m) {
  check("material.density_kg_m3", m.density_kg_m3, ranges::kDensity_kg_m3);
  check("material.youngs_modulus_Pa", m.youngs_modulus_Pa, ranges::kYoungsModulus_Pa);
  check("material.stiffness_ratio", m.stiffness_ratio, ranges::kStiffnessRatio);
  check("material.friction", m.friction, ranges::kFriction);
  check("material.damping_normal", m.damping_normal, ranges::kDampingRatio);
  check("material.damping_tangential", m.damping_tangential, ranges::kDampingRatio);
}

void validate_box(const Box& b) {
  const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || !(hi[a] > lo[a])) {
      std::ostringstream s;
      s << "box: hi_m." << axis[a] << " must be finite and greater than lo_m." << axis[a] << " ("
        << lo[a] << "), got " << hi[a];
      throw ConfigError(s.str());
    }
  }
  if ((b.x_lo == Boundary::periodic) != (b.x_hi == Boundary::periodic))
    throw ConfigError("box.x_lo/x_hi: periodic must be set on both faces");
  if ((b.y_lo == Boundary::periodic) != (b.y_hi == Boundary::periodic))
    throw ConfigError("box.y_lo/y_hi: periodic must be set on both faces");
  if (b.z_lo == Boundary::periodic || b.z_hi == Boundary::periodic)
    throw ConfigError("box.z_lo/z_hi: periodic is allowed in x and y only (wall, reflect, open)");
}

void validate_time_step(const TimeStepRule& t) {
  if (t.dt_s == 0.0)
    check("time_step.fraction", t.fraction,
          t.force ? config_ranges::kForcedTimeStepFraction : config_ranges::kTimeStepFraction);
  else
    check("time_step.dt_s", t.dt_s, config_ranges::kTimeStep_s);
}

}  // namespace

const char* to_string(Boundary b) {
  switch (b) {
    case Boundary::periodic: return "periodic";
    case Boundary::wall: return "wall";
    case Boundary::reflect: return "reflect";
    case Boundary::open: return "open";
  }
  return "unknown";
}

void validate_config(const EngineConfig& c) {
  validate_material(c.material);
  validate_box(c.box);
  validate_time_step(c.time_step);
  const Vec3 g = c.gravity_m_s2;
  if (!std::isfinite(g.x) || !std::isfinite(g.y) || !std::isfinite(g.z) ||
      norm(g) > config_ranges::kMaxGravity_m_s2)
    throw ConfigError("gravity_m_s2 must be finite with magnitude <= " +
                      common::format_number(config_ranges::kMaxGravity_m_s2));
  check("bond_strength_N", c.bond_strength_N, config_ranges::kBondStrength_N);
  check("skin_m", c.skin_m, config_ranges::kSkin_m);
  if (c.threads < 0 || c.threads > config_ranges::kMaxThreads)
    throw ConfigError("threads must be in [0, " + std::to_string(config_ranges::kMaxThreads) +
                      "], got " + std::to_string(c.threads));
}

}  // namespace entrain::dem
