// Sleeping grains: a grain that has been at rest for a hold is frozen (not integrated; with
// Engine::set_skip_resting_pairs its pairs with other frozen grains are not evaluated) and
// woken when the force on it changes beyond a tolerance. With resting pairs skipped, the force
// on a frozen grain is its true imbalance (resting pairs' constant forces, active pairs,
// walls, gravity, external forces), so one test covers a moving grain hitting it, a drag that
// changes and a change of exposure (docs/physics.md (part 2), "Sleeping grains (cost)").
//
// A grain is at rest when its speed and its spin times its radius are below speed_m_s and its
// imbalance max(|F|, |T| / r) is below sleep_accel_m_s2 times its mass; it falls asleep once it
// has stayed at rest for hold_s (applied every batch_steps steps, so that many grains fall
// asleep in one re-split of the pair list). A sleeper wakes when its imbalance exceeds
// wake_accel_m_s2 times its mass (above the sleep tolerance: hysteresis), or when wake() is
// called (a bond of it broke). GrainSleep only ever wakes grains it put to sleep; a grain
// frozen by another owner is left alone, and forget() hands a sleeper over to one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/range.hpp"
#include "dem/core/engine.hpp"

namespace entrain::dem {

/// The sleep knobs in the units of a granular bed: speeds in sqrt(g d), forces in grain
/// weights m g, the hold in sqrt(d / g). Off by default (docs/physics.md (part 2), "Sleeping
/// grains (cost)", for the defaults and the measurement that chose them).
struct SleepSettings {
  bool enabled = false;
  double speed_v_ref = 1e-4;   ///< at rest below this speed (and spin times r)
  double force_G = 0.01;       ///< at rest below this imbalance
  double wake_force_G = 0.03;  ///< a sleeper wakes above this imbalance (> force_G)
  double hold_t_ref = 0.2;     ///< at rest this long before falling asleep
};

/// The allowed values of SleepSettings (checked when enabled); wake_force_G must also exceed
/// force_G.
namespace sleep_ranges {
inline constexpr common::Range kSpeed_v_ref = common::Range::open_closed(0.0, 1e-2);
inline constexpr common::Range kForce_G = common::Range{0.0, 1.0, false, false};  // (0, 1)
inline constexpr common::Range kWakeForce_G = common::Range::open_closed(0.0, 10.0);
inline constexpr common::Range kHold_t_ref = common::Range::closed(0.01, 100.0);
}  // namespace sleep_ranges

/// Throws ConfigError naming the field (prefix + ".speed_v_ref", ...) and its range.
void validate_sleep_settings(const SleepSettings& s, const std::string& prefix);

struct SleepRule {
  double speed_m_s = 0.0;         ///< at rest below this speed (and spin times radius)
  double sleep_accel_m_s2 = 0.0;  ///< at rest below this imbalance per unit mass
  double wake_accel_m_s2 = 0.0;   ///< a sleeper wakes above this imbalance per unit mass
  double hold_s = 0.0;            ///< time at rest before a grain falls asleep
  std::int64_t batch_steps = 16;  ///< grains fall asleep together every this many steps
};

/// The rule of the settings for grains of diameter d_m under gravity g_m_s2.
SleepRule sleep_rule(const SleepSettings& s, double d_m, double g_m_s2);

class GrainSleep {
 public:
  /// Turns on the engine's resting-pair skipping (the sleepers' force is then their imbalance).
  GrainSleep(const SleepRule& rule, Engine& engine);
  /// After a step: wakes sleepers whose imbalance exceeds the wake tolerance, tracks the
  /// awake grains' rest, and (every batch_steps calls) puts to sleep those at rest for the hold.
  /// time_s: the run's clock at the end of the step.
  void update(Engine& engine, double time_s);
  /// Wakes a sleeper (no effect on a grain not asleep).
  void wake(Engine& engine, std::uint64_t id);
  /// Wakes every sleeper and turns resting-pair skipping off again.
  void release(Engine& engine);
  /// Another owner (the deep layer) takes over a sleeper: it stays frozen and is never woken
  /// here.
  void forget(std::uint64_t id);
  bool asleep(std::uint64_t id) const { return id < asleep_.size() && asleep_[id]; }
  std::int64_t sleeping() const { return sleeping_; }
  std::int64_t falls() const { return falls_; }  ///< grains put to sleep so far
  std::int64_t wakes() const { return wakes_; }  ///< sleepers woken so far

 private:
  void grow(std::uint64_t id);
  bool at_rest(const ParticleStore& p, std::size_t i) const;
  double imbalance2(const ParticleStore& p, std::size_t i) const;

  SleepRule rule_;
  std::vector<double> since_;         ///< by id: when the grain's rest began; -1 none
  std::vector<std::uint8_t> asleep_;  ///< by id: put to sleep here
  std::vector<std::uint64_t> fall_, wake_;
  std::int64_t calls_ = 0, sleeping_ = 0, falls_ = 0, wakes_ = 0;
};

}  // namespace entrain::dem
