#include "dem/experiment/bond_tally.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/constants.hpp"

namespace entrain::dem::experiment {

const char* bond_break_name(BondBreak m) {
  switch (m) {
    case BondBreak::tension: return "tension";
    case BondBreak::shear: return "shear";
    case BondBreak::separation: return "separation";
    case BondBreak::removal: return "removal";
  }
  return "unknown";
}

namespace {

// b - a along one axis of the box, the nearest periodic image where the axis is periodic.
double separation_along(double a, double b, double lo, double hi, bool periodic) {
  double d = b - a;
  const double l = hi - lo;
  if (periodic) d -= l * std::round(d / l);
  return d;
}

}  // namespace

void BondTally::record_first(const Engine& engine, const BrokenBond& b, double time_s) {
  if (!engine.contains(b.id_a) || !engine.contains(b.id_b)) return;
  const ParticleStore& p = engine.particles();
  std::size_t lo = engine.index_of(b.id_a), up = engine.index_of(b.id_b);
  if (p.z[up] < p.z[lo]) std::swap(lo, up);
  const Box& box = engine.config().box;
  Vec3 n{separation_along(p.x[lo], p.x[up], box.lo.x, box.hi.x, box.x_lo == Boundary::periodic),
         separation_along(p.y[lo], p.y[up], box.lo.y, box.hi.y, box.y_lo == Boundary::periodic),
         p.z[up] - p.z[lo]};
  const double r = norm(n);
  if (!(r > 0.0)) return;
  n = {n.x / r, n.y / r, n.z / r};
  constexpr double deg = 180.0 / common::kPi;
  first_.found = true;
  first_.mode = b.mode;
  first_.upper_grain_id = p.id[up];
  first_.lower_grain_id = p.id[lo];
  first_.direction = n;
  first_.from_vertical_deg = std::acos(std::clamp(n.z, -1.0, 1.0)) * deg;
  first_.from_downstream_deg = std::atan2(n.y, n.x) * deg;
  first_.exposure_d = (p.z[up] + p.radius[up] - bed_height_->value_m()) / d_;
  first_.time_s = time_s;
}

bool BondTally::after_step(Engine& engine, const WindStep& step) {
  for (const BrokenBond& b : engine.broken_bonds()) {
    if (b.mode == BondBreak::removal) continue;
    if (bed_height_ && !first_.found) record_first(engine, b, step.time_s);
    ++broken_[b.id_a];
    ++broken_[b.id_b];
  }
  engine.clear_broken_bonds();
  return false;
}

int BondTally::count(std::uint64_t id) const {
  const auto it = broken_.find(id);
  return it == broken_.end() ? 0 : it->second;
}

}  // namespace entrain::dem::experiment
