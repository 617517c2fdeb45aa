#include "dem/core/grain_sleep.hpp"

#include <algorithm>
#include <cmath>

#include "dem/core/error.hpp"

namespace entrain::dem {

void validate_sleep_settings(const SleepSettings& s, const std::string& prefix) {
  if (!s.enabled) return;
  namespace r = sleep_ranges;
  using common::check_range;
  try {
    check_range(prefix + ".speed_v_ref", s.speed_v_ref, r::kSpeed_v_ref, "sqrt(g d)");
    check_range(prefix + ".force_G", s.force_G, r::kForce_G, "m g");
    check_range(prefix + ".wake_force_G", s.wake_force_G,
                common::Range{s.force_G, r::kWakeForce_G.hi, false, true}, "m g (above force_G)");
    check_range(prefix + ".hold_t_ref", s.hold_t_ref, r::kHold_t_ref, "sqrt(d / g)");
  } catch (const common::FieldError& e) {
    throw ConfigError(e.what());
  }
}

SleepRule sleep_rule(const SleepSettings& s, double d, double g) {
  SleepRule r;
  r.speed_m_s = s.speed_v_ref * std::sqrt(g * d);
  r.sleep_accel_m_s2 = s.force_G * g;
  r.wake_accel_m_s2 = s.wake_force_G * g;
  r.hold_s = s.hold_t_ref * std::sqrt(d / g);
  return r;
}

GrainSleep::GrainSleep(const SleepRule& rule, Engine& engine) : rule_(rule) {
  engine.set_skip_resting_pairs(true);
}

void GrainSleep::grow(std::uint64_t id) {
  if (id < since_.size()) return;
  const std::size_t n = std::max<std::size_t>(id + 1, 2 * since_.size());
  since_.resize(n, -1.0);
  asleep_.resize(n, 0);
}

// The larger of |F|^2 and |T / r|^2: the force that would set the grain sliding or rolling.
double GrainSleep::imbalance2(const ParticleStore& p, std::size_t i) const {
  const double f2 = p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i] + p.fz[i] * p.fz[i];
  const double t2 = (p.tx[i] * p.tx[i] + p.ty[i] * p.ty[i] + p.tz[i] * p.tz[i]) /
                    (p.radius[i] * p.radius[i]);
  return std::max(f2, t2);
}

bool GrainSleep::at_rest(const ParticleStore& p, std::size_t i) const {
  const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
  const double w2 = (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]) *
                    (p.radius[i] * p.radius[i]);
  const double s2 = rule_.speed_m_s * rule_.speed_m_s;
  const double a = rule_.sleep_accel_m_s2 * p.mass[i];
  return v2 < s2 && w2 < s2 && imbalance2(p, i) < a * a;
}

void GrainSleep::update(Engine& engine, double t) {
  const ParticleStore& p = engine.particles();
  const bool batch = ++calls_ % rule_.batch_steps == 0;
  fall_.clear();
  wake_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint64_t id = p.id[i];
    grow(id);
    if (p.frozen[i]) {
      if (!asleep_[id]) continue;  // frozen by another owner
      const double a = rule_.wake_accel_m_s2 * p.mass[i];
      if (imbalance2(p, i) > a * a) wake_.push_back(id);
      continue;
    }
    if (!at_rest(p, i)) {
      since_[id] = -1.0;
      continue;
    }
    if (since_[id] < 0.0) since_[id] = t;
    if (batch && t - since_[id] >= rule_.hold_s) fall_.push_back(id);
  }
  for (std::uint64_t id : wake_) wake(engine, id);
  for (std::uint64_t id : fall_) {
    engine.set_frozen(id, true);
    asleep_[id] = 1;
    ++sleeping_;
    ++falls_;
  }
}

void GrainSleep::wake(Engine& engine, std::uint64_t id) {
  if (!asleep(id)) return;
  asleep_[id] = 0;
  since_[id] = -1.0;
  --sleeping_;
  ++wakes_;
  if (engine.contains(id)) engine.set_frozen(id, false);
}

void GrainSleep::forget(std::uint64_t id) {
  if (!asleep(id)) return;
  asleep_[id] = 0;
  since_[id] = -1.0;
  --sleeping_;
}

void GrainSleep::release(Engine& engine) {
  const ParticleStore& p = engine.particles();
  std::vector<std::uint64_t> ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (asleep(p.id[i])) ids.push_back(p.id[i]);
  for (std::uint64_t id : ids) wake(engine, id);
  std::fill(asleep_.begin(), asleep_.end(), 0);
  sleeping_ = 0;
  engine.set_skip_resting_pairs(false);
}

}  // namespace entrain::dem
