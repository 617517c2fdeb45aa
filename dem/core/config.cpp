#include "dem/core/config.hpp"

#include <cmath>
#include <sstream>

#include "dem/core/error.hpp"

namespace entrain::dem {

namespace {

void check_range(const char* field, double v, double lo, double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) {
    std::ostringstream m;
    m << field << " must be in " << (lo_open ? "(" : "[") << lo << ", " << hi
      << (hi_open ? ")" : "]") << ", got " << v;
    throw ConfigError(m.str());
  }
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
  const Material& m = c.material;
  check_range("material.density_kg_m3", m.density_kg_m3, 0.0, 1e5, true, false);
  check_range("material.youngs_modulus_Pa", m.youngs_modulus_Pa, 0.0, 1e12, true, false);
  check_range("material.stiffness_ratio", m.stiffness_ratio, 1.0, 100.0, false, false);
  check_range("material.friction", m.friction, 0.0, 10.0, false, false);
  check_range("material.damping_normal", m.damping_normal, 0.0, 1.0, false, true);
  check_range("material.damping_tangential", m.damping_tangential, 0.0, 1.0, false, true);

  const Box& b = c.box;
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

  const TimeStepRule& t = c.time_step;
  if (t.dt_s == 0.0) {
    if (t.force)
      check_range("time_step.fraction", t.fraction, 0.0, 1.0, true, false);
    else
      check_range("time_step.fraction", t.fraction, 0.0, TimeStepRule::max_fraction, true, false);
  } else {
    check_range("time_step.dt_s", t.dt_s, 0.0, 1.0, true, false);
  }
  const Vec3 g = c.gravity_m_s2;
  if (!std::isfinite(g.x) || !std::isfinite(g.y) || !std::isfinite(g.z) || norm(g) > 1e4)
    throw ConfigError("gravity_m_s2 must be finite with magnitude <= 1e4");
  check_range("bond_strength_N", c.bond_strength_N, 0.0, 1e6, false, false);
  check_range("skin_m", c.skin_m, 0.0, 1.0, false, false);
  if (c.threads < 0 || c.threads > 1024)
    throw ConfigError("threads must be in [0, 1024], got " + std::to_string(c.threads));
}

}  // namespace entrain::dem
