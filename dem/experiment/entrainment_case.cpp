#include "dem/experiment/entrainment_case.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "dem/core/error.hpp"
#include "dem/experiment/aero_drag.hpp"
#include "dem/experiment/bed_height.hpp"

namespace entrain::dem::experiment {

namespace {

void check_range(double v, double lo, double hi, const std::string& field, bool lo_open = false) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw ConfigError("case." + field + " must be in " + (lo_open ? "(" : "[") +
                      std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                      std::to_string(v));
}

double grain_mass(const CaseSpec& s) {
  return M_PI / 6.0 * s.diameter_m * s.diameter_m * s.diameter_m * s.density_kg_m3;
}

constexpr double kGravity = 9.8;

fluid::WindProfile wind_at(const CaseSpec& s, double u_star) {
  if (s.wind_table_z_m.empty())
    return fluid::WindProfile::log_law(u_star, s.z0_d * s.diameter_m, s.kappa);
  return fluid::WindProfile::table(s.wind_table_z_m, s.wind_table_u_m_s)
      .at_u_star(u_star, s.table_u_star_m_s);
}

// Regularized upper incomplete gamma Q(a, x): series below a + 1, continued fraction above.
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double lg = std::lgamma(a);
  if (x < a + 1.0) {
    double sum = 1.0 / a, term = sum;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < 1e-15 * std::fabs(sum)) break;
    }
    return std::max(0.0, 1.0 - sum * std::exp(-x + a * std::log(x) - lg));
  }
  // Lentz's continued fraction for Q.
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, dd = 1.0 / b, h = dd;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    dd = an * dd + b;
    if (std::fabs(dd) < tiny) dd = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    dd = 1.0 / dd;
    const double del = dd * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - lg) * h;
}

// Deep grains: frozen layer and parked grains (entrainment_case.hpp, frozen_depth_d).
class DeepGrains {
 public:
  DeepGrains(double depth_m, double support_m) : depth_(depth_m), support_(support_m) {}

  void update(Engine& e, double h_bed) {
    const double freeze_below = h_bed - depth_;
    const double park_below = freeze_below - support_;
    // Bring back parked grains that are now inside the support layer, frozen.
    for (std::size_t k = 0; k < parked_.size();) {
      if (parked_[k].position_m.z >= park_below) {
        GrainInit g = parked_[k];
        g.frozen = true;
        g.id = 0;
        e.add_grain(g);
        parked_[k] = parked_.back();
        parked_.pop_back();
      } else {
        ++k;
      }
    }
    const ParticleStore& p = e.particles();
    std::vector<std::uint64_t> park, freeze, thaw;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.z[i] < park_below && p.frozen[i]) {
        park.push_back(p.id[i]);
        GrainInit g;
        g.radius_m = p.radius[i];
        g.position_m = {p.x[i], p.y[i], p.z[i]};
        parked_.push_back(g);
      } else if (p.z[i] < freeze_below && !p.frozen[i]) {
        freeze.push_back(p.id[i]);
      } else if (p.z[i] >= freeze_below && p.frozen[i]) {
        thaw.push_back(p.id[i]);
      }
    }
    for (auto id : freeze) e.set_frozen(id, true);
    for (auto id : thaw) e.set_frozen(id, false);
    if (!park.empty()) e.remove_grains(park);
    // Only frozen grains are parked, so a grain frozen in this call is parked at the next one:
    // nothing moving ever loses a partner.
    frozen_ = 0;
    for (std::size_t i = 0; i < p.size(); ++i) frozen_ += p.frozen[i] ? 1 : 0;
  }
  std::int64_t frozen() const { return frozen_; }
  std::int64_t parked() const { return static_cast<std::int64_t>(parked_.size()); }

 private:
  double depth_, support_;
  std::vector<GrainInit> parked_;
  std::int64_t frozen_ = 0;
};

// Path length of each grain since the wind started (TakeoffEvent::path_length_m), kept by engine
// slot: the engine reorders its grains only when it rebuilds its lists or adds or removes grains,
// so ids are matched to slots only then, not once per grain and step through a hash map.
class PathLengths {
 public:
  // Slot-aligned lengths for the engine's current order.
  double* sync(const ParticleStore& p) {
    const std::size_t n = p.size();
    if (n == ids_.size() && std::equal(ids_.begin(), ids_.end(), p.id.begin())) return len_.data();
    std::vector<std::pair<std::uint64_t, double>> old;
    old.reserve(ids_.size());
    for (std::size_t k = 0; k < ids_.size(); ++k)
      if (len_[k] != 0.0) old.emplace_back(ids_[k], len_[k]);
    std::sort(old.begin(), old.end());
    ids_.assign(p.id.begin(), p.id.end());
    len_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = std::lower_bound(old.begin(), old.end(), std::make_pair(ids_[i], -1.0));
      if (it != old.end() && it->first == ids_[i]) len_[i] = it->second;
    }
    return len_.data();
  }

 private:
  std::vector<std::uint64_t> ids_;
  std::vector<double> len_;
};

}  // namespace

void validate_case_spec(const CaseSpec& s) {
  check_range(s.density_kg_m3, 0.0, 1e5, "density_kg_m3", true);
  check_range(s.diameter_m, 0.0, 0.1, "diameter_m", true);
  check_range(s.youngs_modulus_Pa, 0.0, 1e12, "youngs_modulus_Pa", true);
  check_range(s.stiffness_ratio, 1.0, 100.0, "stiffness_ratio");
  check_range(s.friction, 0.0, 10.0, "friction");
  check_range(s.damping_normal, 0.0, 0.999999, "damping_normal");
  check_range(s.damping_tangential, 0.0, 0.999999, "damping_tangential");
  check_range(s.bond_strength_G, 0.0, 1000.0, "bond_strength_G");
  check_range(s.air.density_kg_m3, 0.0, 1e4, "air.density_kg_m3", true);
  check_range(s.air.kinematic_viscosity_m2_s, 0.0, 1.0, "air.kinematic_viscosity_m2_s", true);
  check_range(s.kappa, 0.0, 2.0, "kappa", true);
  check_range(s.z0_d, 0.0, 10.0, "z0_d", true);
  if (!s.wind_table_z_m.empty() || !s.wind_table_u_m_s.empty()) {
    fluid::WindProfile::table(s.wind_table_z_m, s.wind_table_u_m_s);  // validates the table
    check_range(s.table_u_star_m_s, 0.0, 100.0, "table_u_star_m_s", true);
  }
  if (s.aero.lift) check_range(s.aero.lift_coefficient, 0.0, 10.0, "aero.lift_coefficient");
  if (s.aero.shading) check_range(s.aero.shading_slope, 0.0, 100.0, "aero.shading_slope", true);
  check_range(s.threshold_window_s, 0.0, 100.0, "threshold_window_s", true);
  check_range(s.rate_duration_s, 0.0, 100.0, "rate_duration_s", true);
  check_range(s.rate_transient_s, 0.0, s.rate_duration_s, "rate_transient_s");
  if (s.rate_transient_s >= s.rate_duration_s)
    throw ConfigError("case.rate_transient_s must be < rate_duration_s");
  check_range(s.rate_blocks, 2, 100, "rate_blocks");
  check_range(s.rate_max_erosion_d, 0.0, 1000.0, "rate_max_erosion_d");
  if (s.rate_max_erosion_d > 0.0 && s.rate_max_erosion_d < 0.25)
    throw ConfigError("case.rate_max_erosion_d must be 0 (off) or in [0.25, 1000] (a quarter of a "
                      "grain layer at least), got " + std::to_string(s.rate_max_erosion_d));
  check_range(s.frozen_depth_d, 0.0, 1000.0, "frozen_depth_d");
  if (s.frozen_depth_d > 0.0 && s.frozen_depth_d < 1.5)
    throw ConfigError("case.frozen_depth_d must be 0 (off) or >= 1.5 (a surface grain's "
                      "neighbours below must move), got " + std::to_string(s.frozen_depth_d));
  check_range(static_cast<double>(s.refreeze_every_steps), 1.0, 1e9, "refreeze_every_steps");
  check_range(s.trajectory_sample, 0, 100000, "trajectory_sample");
  check_range(static_cast<double>(s.trajectory_every_steps), 1.0, 1e9, "trajectory_every_steps");
  if (s.trajectory_sample > 0 && s.trajectory_dir.empty())
    throw ConfigError("case.trajectory_dir must be set when trajectory_sample > 0");
  bed::validate_bed_spec(bed_spec_of(s));
}

bed::BedSpec bed_spec_of(const CaseSpec& s) {
  bed::BedSpec b;
  b.material.density_kg_m3 = s.density_kg_m3;
  b.material.youngs_modulus_Pa = s.youngs_modulus_Pa;
  b.material.stiffness_ratio = s.stiffness_ratio;
  b.material.friction = s.friction;
  b.material.damping_normal = s.damping_normal;
  b.material.damping_tangential = s.damping_tangential;
  b.diameter_m = s.diameter_m;
  b.box_x_d = s.box_x_d;
  b.box_y_d = s.box_y_d;
  b.box_z_d = s.box_z_d;
  b.grain_count = s.grain_count;
  b.seed = s.bed_seed;
  b.h0_rule = s.h0_rule;
  b.h0_d = s.h0_d;
  b.insert_height_d = s.insert_height_d;
  b.dt_fraction = s.dt_fraction;
  b.threads = s.threads;
  return b;
}

PreparedBed prepare_bed(const CaseSpec& s, const std::string& cache_dir,
                        const ProgressFn& progress) {
  validate_case_spec(s);
  const bed::BedSpec b = bed_spec_of(s);
  const bed::CachedBed c = bed::get_or_build_bed(b, cache_dir, progress);
  PreparedBed out;
  out.state_path = c.state_path;
  out.stats = c.stats;
  out.from_cache = c.from_cache;
  out.key_hash = bed::bed_key_hash(b);
  return out;
}

double shao_lu_threshold_m_s(const CaseSpec& s) {
  const double rf = s.air.density_kg_m3, d = s.diameter_m;
  const double gamma = s.bond_strength_G * grain_mass(s) * kGravity / d;  // gamma = F_Phi / d
  return 0.111 * std::sqrt((s.density_kg_m3 - rf) / rf * kGravity * d + gamma / (rf * d));
}

double threshold_guess_m_s(const CaseSpec& s, const std::vector<KnownThreshold>& known,
                           int* points_used) {
  std::vector<KnownThreshold> k;
  for (const KnownThreshold& t : known)
    if (std::isfinite(t.u_star_t_m_s) && t.u_star_t_m_s > 0.0 && std::isfinite(t.bond_strength_G) &&
        t.bond_strength_G >= 0.0 && t.bond_strength_G != s.bond_strength_G)
      k.push_back(t);
  const double c = s.bond_strength_G;
  auto sl2 = [&](double g) {
    CaseSpec t = s;
    t.bond_strength_G = g;
    const double u = shao_lu_threshold_m_s(t);
    return u * u;
  };
  if (points_used) *points_used = 0;
  if (k.empty()) return shao_lu_threshold_m_s(s);
  // Nearest two bond strengths in F_Phi (ties: the weaker bond first, so the order of `known`
  // does not matter).
  std::sort(k.begin(), k.end(), [c](const KnownThreshold& a, const KnownThreshold& b) {
    const double da = std::fabs(a.bond_strength_G - c), db = std::fabs(b.bond_strength_G - c);
    return da != db ? da < db : a.bond_strength_G < b.bond_strength_G;
  });
  const KnownThreshold& a = k[0];
  const KnownThreshold* b = nullptr;
  for (const KnownThreshold& t : k)
    if (t.bond_strength_G != a.bond_strength_G) {
      b = &t;
      break;
    }
  if (points_used) *points_used = b ? 2 : 1;
  const double a2 = a.u_star_t_m_s * a.u_star_t_m_s;
  const double u2 =
      b ? a2 + (b->u_star_t_m_s * b->u_star_t_m_s - a2) / (b->bond_strength_G - a.bond_strength_G) *
                   (c - a.bond_strength_G)
        : a2 + sl2(c) - sl2(a.bond_strength_G);
  double floor_u = 0.0;
  for (const KnownThreshold& t : k)
    if (t.bond_strength_G < c) floor_u = std::max(floor_u, t.u_star_t_m_s);
  const double u = std::max(u2 > 0.0 ? std::sqrt(u2) : 0.0, floor_u);
  return u > 0.0 ? u : shao_lu_threshold_m_s(s);  // a line falling through zero, nothing weaker
}

WindRun run_wind(const CaseSpec& s, const PreparedBed& bed, double u_star,
                 const WindRunOptions& opt, const ProgressFn& progress) {
  validate_case_spec(s);
  if (!(u_star >= 0.0) || !std::isfinite(u_star))
    throw ConfigError("u_star_m_s must be finite and >= 0, got " + std::to_string(u_star));
  if (!(opt.duration_s > 0.0) || !std::isfinite(opt.duration_s))
    throw ConfigError("duration_s must be finite and > 0, got " + std::to_string(opt.duration_s));
  if (opt.stop_at_rest && !(opt.rest_speed_v_ref > 0.0 && opt.rest_speed_v_ref <= 1e-2))
    throw ConfigError("rest_speed_v_ref must be in (0, 0.01], got " +
                      std::to_string(opt.rest_speed_v_ref));
  if (opt.stop_at_rest && !(opt.rest_hold_t_ref >= 0.1 && opt.rest_hold_t_ref <= 100.0))
    throw ConfigError("rest_hold_t_ref must be in [0.1, 100], got " +
                      std::to_string(opt.rest_hold_t_ref));
  if (!(opt.max_erosion_m >= 0.0) || !std::isfinite(opt.max_erosion_m))
    throw ConfigError("max_erosion_m must be finite and >= 0 (0 = no limit), got " +
                      std::to_string(opt.max_erosion_m));
  const auto wall0 = std::chrono::steady_clock::now();
  const double d = s.diameter_m;

  Engine e = Engine::load_state(bed.state_path);
  Effects eff = e.config().effects;
  eff.external_forces = true;
  eff.bonds = s.bond_strength_G > 0.0;
  e.set_effects(eff);
  TimeStepRule rule;
  rule.fraction = s.dt_fraction;
  e.set_time_step(rule);
  if (eff.bonds) {
    // Bonds on every contact of the calm bed when the wind starts (docs/physics.md (part 2)).
    e.set_bond_strength(s.bond_strength_G * grain_mass(s) * kGravity);
    e.form_bonds();
  }
  e.clear_broken_bonds();

  const Box& box = e.config().box;
  const double lx = box.hi.x - box.lo.x, ly = box.hi.y - box.lo.y;
  BedHeight hb(bed.stats.h_bed_m + box.lo.z, bed.stats.porosity, lx * ly);
  auto drag = std::make_shared<AeroDrag>(wind_at(s, u_star), s.air, s.aero, s.density_kg_m3, lx, ly);
  drag->set_h_bed(hb.value_m());
  e.add_external_force(drag);

  WindRun run;
  run.u_star_m_s = u_star;
  run.dt_s = e.dt_s();
  run.dt_min_s = run.dt_s;
  run.h_bed_start_m = hb.value_m();
  run.grains_start = static_cast<std::int64_t>(e.size());
  std::unique_ptr<DeepGrains> deep;
  if (s.frozen_depth_d > 0.0) {
    deep = std::make_unique<DeepGrains>(s.frozen_depth_d * d, 2.0 * d);
    deep->update(e, hb.value_m());
    deep->update(e, hb.value_m());  // the second call parks what the first froze
  }

  const double t0 = e.time_s();
  // The step adapts to the fastest grain (see WindRun::dt_s): a fixed bound from the wind speed
  // would cost the strong winds of cohesive beds (2x a 50 G threshold) a step ~10x smaller
  // than the contacts need, although no grain on the bed moves near the wind speed: a grain is
  // removed one d above H_bed, long before drag (relaxation time ~0.1-1 s) brings it there.
  // Drag adds at most ~1e-2 m/s per step, so the fastest grain's speed is a safe bound for the
  // next step, and the engine still refuses any move beyond the skin.
  double dt_base = e.dt_s();  // the contact rule's step; follows the grains in the box
  const double skin = e.config().skin_m > 0.0 ? e.config().skin_m : 0.1 * d;  // engine default
  double dt = dt_base;
  int level = 0;  // dt = dt_base / 2^level
  const double duration = opt.duration_s;
  const double report_dt = duration / 200.0;
  double elapsed = 0.0, next_report = report_dt;
  PathLengths path;
  std::unordered_map<std::uint64_t, int> broken;
  std::unordered_map<std::uint64_t, Trajectory> moving;  // trajectory buffers, from rest
  const double v_ref = std::sqrt(kGravity * d);
  const double v_start = 0.02 * v_ref, v_rest = 2.0e-3 * v_ref;
  const bool record = s.trajectory_sample > 0;
  const double grain_volume = M_PI / 6.0 * d * d * d;
  std::vector<std::uint64_t> leaving;
  // At rest (WindRunOptions::stop_at_rest), speeds compared as squares.
  const double v_still2 = std::pow(opt.rest_speed_v_ref * v_ref, 2);
  const double rest_hold_s = opt.rest_hold_t_ref * std::sqrt(d / kGravity);
  double rest_since = -1.0, rest_max2[2] = {0.0, 0.0};

  // Same step count as ceil(duration / dt - 1e-9) while dt stays at dt_base.
  for (std::int64_t k = 0; elapsed < duration - 1e-9 * dt; ++k) {
    // The engine's own step: parked grains coming back (DeepGrains) or removed ones change the
    // contact rule's bound, so time is read from the engine, never summed from a stale dt.
    dt = e.dt_s();
    if (!(dt > 0.0)) break;  // an engine that never held a grain has no step: nothing to blow
    if (level == 0) dt_base = dt;
    e.step();
    elapsed = e.time_s() - t0;
    run.max_step_displacement_m =
        std::max(run.max_step_displacement_m, e.stats().max_displacement_per_step_m);
    const ParticleStore& p = e.particles();
    const double t = e.time_s() - t0;
    std::int64_t active = 0;
    double v2max = 0.0;
    double* const len = path.sync(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.frozen[i]) continue;
      ++active;
      const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
      if (v2 > 0.0) len[i] += std::sqrt(v2) * dt;
      v2max = std::max(v2max, v2);
    }
    run.cost.particle_steps += static_cast<double>(active);
    for (const BrokenBond& b : e.broken_bonds()) {
      ++broken[b.id_a];
      ++broken[b.id_b];
    }
    e.clear_broken_bonds();

    if (record && (k % s.trajectory_every_steps == 0) &&
        static_cast<int>(run.trajectories.size()) < s.trajectory_sample) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.frozen[i] || p.z[i] + p.radius[i] < hb.value_m()) continue;
        const double sp = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
        auto it = moving.find(p.id[i]);
        if (it == moving.end()) {
          if (sp < v_start) continue;
          it = moving.emplace(p.id[i], Trajectory{p.id[i], {}}).first;
        } else if (sp < v_rest) {
          moving.erase(it);  // back at rest: the trajectory starts again when it moves
          continue;
        }
        it->second.points.push_back({t, p.x[i], p.y[i], p.z[i], sp});
      }
    }

    // Take-off (Sec. 2.4 step 4): centre one mean diameter above H_bed.
    leaving.clear();
    const double z_takeoff = hb.value_m() + d;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.z[i] <= z_takeoff) continue;
      TakeoffEvent ev;
      ev.grain_id = p.id[i];
      ev.time_s = t;
      ev.position_m = {p.x[i], p.y[i], p.z[i]};
      ev.velocity_m_s = {p.vx[i], p.vy[i], p.vz[i]};
      ev.angular_velocity_rad_s = {p.wx[i], p.wy[i], p.wz[i]};
      ev.speed_m_s = norm(ev.velocity_m_s);
      ev.alpha_deg = takeoff_alpha_deg(ev.velocity_m_s);
      ev.beta_deg = takeoff_beta_deg(ev.velocity_m_s);
      const auto bi = broken.find(ev.grain_id);
      ev.bonds_broken = bi == broken.end() ? 0 : bi->second;
      ev.path_length_m = len[i];
      ev.h_bed_m = hb.value_m();
      if (record) {
        auto it = moving.find(ev.grain_id);
        if (it != moving.end() && static_cast<int>(run.trajectories.size()) < s.trajectory_sample) {
          it->second.points.push_back({t, p.x[i], p.y[i], p.z[i], ev.speed_m_s});
          run.trajectories.push_back(std::move(it->second));
        }
        if (it != moving.end()) moving.erase(it);
      }
      run.events.push_back(ev);
      leaving.push_back(ev.grain_id);
    }
    if (!leaving.empty()) {
      if (run.first_takeoff_s < 0.0) run.first_takeoff_s = run.events[run.events.size() - leaving.size()].time_s;
      e.remove_grains(leaving);
      e.clear_broken_bonds();  // bonds cut by the removal are not broken "on the way"
      for (auto id : leaving) {
        hb.remove_volume(grain_volume);  // Eq. 11
        broken.erase(id);
      }
      drag->set_h_bed(hb.value_m());
    }
    run.cost.steps = k + 1;
    // The bed has come down as far as the run may take it (WindRunOptions::max_erosion_m); the
    // 1e-12 lets a drop summed grain by grain meet a limit that is an exact number of grains.
    const bool eroded = opt.max_erosion_m > 0.0 &&
                        run.h_bed_start_m - hb.value_m() >= opt.max_erosion_m * (1.0 - 1e-12);
    if (deep && (k + 1) % s.refreeze_every_steps == 0) deep->update(e, hb.value_m());
    if (progress && (elapsed >= next_report || elapsed >= duration - 1e-9 * dt)) {
      progress({"wind u*=" + std::to_string(u_star), std::min(elapsed, duration), duration});
      next_report += report_dt;
    }
    if (opt.stop_at_first_takeoff && !run.events.empty()) break;
    if (eroded) {
      run.ended_eroded = true;
      break;
    }
    if (opt.stop_at_rest) {
      // At rest for the hold: all below the rest speed, and the fastest no faster in the hold's
      // second half than in its first (a grain starting to roll out, or rocking ever wider,
      // speeds up; a settling bed decays, a lone roller keeps its speed).
      if (!(v2max < v_still2)) {
        rest_since = -1.0;
      } else if (rest_since < 0.0) {
        rest_since = t;
        rest_max2[0] = rest_max2[1] = v2max;
      } else {
        double& half = rest_max2[t - rest_since < 0.5 * rest_hold_s ? 0 : 1];
        half = std::max(half, v2max);
        if (t - rest_since >= rest_hold_s) {
          if (rest_max2[1] <= 1.0201 * rest_max2[0]) {  // within 1% in speed
            run.ended_at_rest = true;
            run.at_rest_from_s = rest_since;
            break;
          }
          rest_since = t;  // something speeds up: hold again from here
          rest_max2[0] = rest_max2[1] = v2max;
        }
      }
    }
    // Next step: halve while the fastest grain would cross > skin / 2 (the engine refuses
    // > skin), double back (never above dt_base) while it would cross < skin / 4 at twice the step.
    const double vmax = std::sqrt(v2max);
    int want = level;
    while (vmax * (dt_base / std::ldexp(1.0, want)) > 0.5 * skin && want < 40) ++want;
    while (want > 0 && vmax * (dt_base / std::ldexp(1.0, want - 1)) < 0.25 * skin) --want;
    if (want != level) {
      level = want;
      dt = dt_base / std::ldexp(1.0, level);
      TimeStepRule r = rule;
      if (level > 0) r.dt_s = dt;
      e.set_time_step(r);
      ++run.dt_changes;
      run.dt_min_s = std::min(run.dt_min_s, dt);
    }
  }
  run.duration_s = e.time_s() - t0;
  run.h_bed_end_m = hb.value_m();
  run.parked_end = deep ? deep->parked() : 0;
  // Parked grains are part of the bed: the count balance includes them.
  run.grains_end = static_cast<std::int64_t>(e.size()) + run.parked_end;
  run.frozen_end = 0;
  for (std::size_t i = 0; i < e.particles().size(); ++i) run.frozen_end += e.particles().frozen[i];
  run.cost.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return run;
}

ThresholdResult find_threshold(const CaseSpec& s, const PreparedBed& bed,
                               const ThresholdSearch& q, const ProgressFn& progress) {
  validate_case_spec(s);
  if (!(q.growth > 1.0 && q.growth <= 10.0))
    throw ConfigError("threshold.growth must be in (1, 10], got " + std::to_string(q.growth));
  if (!(q.relative_tolerance > 0.0 && q.relative_tolerance < 1.0))
    throw ConfigError("threshold.relative_tolerance must be in (0, 1), got " +
                      std::to_string(q.relative_tolerance));
  if (q.max_probes < 2 || q.max_probes > 1000)
    throw ConfigError("threshold.max_probes must be in [2, 1000], got " +
                      std::to_string(q.max_probes));
  if (!(q.u_star_guess_m_s >= 0.0))
    throw ConfigError("threshold.u_star_guess_m_s must be >= 0");
  if (q.initial_growth != 0.0 && !(q.initial_growth > 1.0 && q.initial_growth <= q.growth))
    throw ConfigError("threshold.initial_growth must be 0 or in (1, growth = " +
                      std::to_string(q.growth) + "], got " + std::to_string(q.initial_growth));
  ThresholdResult r;
  r.window_s = s.threshold_window_s;
  WindRunOptions o;
  o.duration_s = s.threshold_window_s;
  o.stop_at_first_takeoff = true;
  o.stop_at_rest = q.stop_at_rest;
  auto probe = [&](double u) {
    ProgressFn inner;
    if (progress) {
      const int k = static_cast<int>(r.probes.size());
      inner = [&, k](const Progress& pr) {
        progress({"threshold probe " + std::to_string(k + 1) + " " + pr.stage, pr.done, pr.total});
      };
    }
    CaseSpec c = s;
    c.trajectory_sample = 0;
    const WindRun w = run_wind(c, bed, u, o, inner);
    r.cost.steps += w.cost.steps;
    r.cost.particle_steps += w.cost.particle_steps;
    r.cost.wall_s += w.cost.wall_s;
    ThresholdProbe pr{u, w.first_takeoff_s >= 0.0, w.first_takeoff_s, w.ended_at_rest,
                      w.duration_s};
    r.probes.push_back(pr);
    return pr;
  };
  double u = q.u_star_guess_m_s > 0.0 ? q.u_star_guess_m_s : shao_lu_threshold_m_s(s);
  double lo = -1.0, hi = -1.0, t_hi = -1.0;
  // Bracketing factor: initial_growth, squared after each probe, capped at growth.
  double g = q.initial_growth > 0.0 ? q.initial_growth : q.growth;
  auto next_g = [&] {
    const double f = g;
    g = std::min(q.growth, g * g);
    return f;
  };
  ThresholdProbe p0 = probe(u);
  if (p0.entrained) {
    hi = u;
    t_hi = p0.first_takeoff_s;
    while (lo < 0.0) {
      if (static_cast<int>(r.probes.size()) >= q.max_probes)
        throw RuntimeError("threshold: no u* without take-off found down to " + std::to_string(hi));
      const ThresholdProbe p = probe(hi / next_g());
      if (p.entrained) {
        hi = p.u_star_m_s;
        t_hi = p.first_takeoff_s;
      } else {
        lo = p.u_star_m_s;
      }
    }
  } else {
    lo = u;
    while (hi < 0.0) {
      if (static_cast<int>(r.probes.size()) >= q.max_probes)
        throw RuntimeError("threshold: no take-off within " + std::to_string(s.threshold_window_s) +
                           " s up to u* = " + std::to_string(lo) + " m/s");
      const ThresholdProbe p = probe(lo * next_g());
      if (p.entrained) {
        hi = p.u_star_m_s;
        t_hi = p.first_takeoff_s;
      } else {
        lo = p.u_star_m_s;
      }
    }
  }
  while (hi - lo > q.relative_tolerance * hi && static_cast<int>(r.probes.size()) < q.max_probes) {
    const ThresholdProbe p = probe(0.5 * (lo + hi));
    if (p.entrained) {
      hi = p.u_star_m_s;
      t_hi = p.first_takeoff_s;
    } else {
      lo = p.u_star_m_s;
    }
  }
  r.lower_m_s = lo;
  r.upper_m_s = hi;
  r.bracket_width_m_s = hi - lo;
  r.u_star_t_m_s = 0.5 * (lo + hi);
  r.t_crit_s = t_hi;
  r.converged = hi - lo <= q.relative_tolerance * hi;
  return r;
}

RateResult measure_rate(const CaseSpec& s, const PreparedBed& bed, double u_star,
                        const ProgressFn& progress) {
  validate_case_spec(s);
  WindRunOptions o;
  o.duration_s = s.rate_duration_s;
  o.max_erosion_m = s.rate_max_erosion_d * s.diameter_m;
  RateResult r;
  r.u_star_m_s = u_star;
  r.run = run_wind(s, bed, u_star, o, progress);
  r.t_crit_s = r.run.first_takeoff_s;
  const double area = s.box_x_d * s.box_y_d * s.diameter_m * s.diameter_m;
  r.block_counts.assign(static_cast<std::size_t>(s.rate_blocks), 0);
  if (r.run.first_takeoff_s < 0.0) {
    // No take-off at all: rate 0 over the whole run, one-count scale as its uncertainty.
    r.window_start_s = 0.0;
    r.window_end_s = r.run.duration_s;
    r.rate_uncertainty_per_m2_s = 1.0 / (area * r.run.duration_s);
    r.steady = true;
    r.steadiness_p_value = 1.0;
  } else {
    r.window_start_s = r.run.first_takeoff_s + s.rate_transient_s;
    r.window_end_s = r.run.duration_s;
    if (r.run.ended_eroded) {
      // A bed lifted faster than the transient lasts: the window keeps at least the second
      // half of the eroded grains (from the take-off that brought the bed down by half the
      // allowed depth), start-up included, rather than nothing.
      const TakeoffEvent& half = r.run.events[(r.run.events.size() - 1) / 2];
      r.window_start_s = std::min(r.window_start_s, half.time_s);
    }
    const double T = r.window_end_s - r.window_start_s;
    if (T > 0.0) {
      for (const TakeoffEvent& ev : r.run.events) {
        if (ev.time_s < r.window_start_s || ev.time_s > r.window_end_s) continue;
        ++r.count_in_window;
        const int b = std::min(s.rate_blocks - 1,
                               static_cast<int>((ev.time_s - r.window_start_s) / T * s.rate_blocks));
        ++r.block_counts[static_cast<std::size_t>(b)];
      }
      const double n = static_cast<double>(r.count_in_window);
      r.rate_per_m2_s = n / (area * T);
      r.rate_uncertainty_per_m2_s = std::sqrt(std::max(n, 1.0)) / (area * T);
      // Steadiness: chi-square of block counts against their mean, and halves compared.
      const double mean = n / s.rate_blocks;
      double chi2 = 0.0;
      for (auto c : r.block_counts) chi2 += mean > 0.0 ? (c - mean) * (c - mean) / mean : 0.0;
      r.steadiness_p_value = mean > 0.0 ? gamma_q(0.5 * (s.rate_blocks - 1), 0.5 * chi2) : 0.0;
      double first = 0.0, second = 0.0;
      for (const TakeoffEvent& ev : r.run.events) {
        if (ev.time_s < r.window_start_s || ev.time_s > r.window_end_s) continue;
        (ev.time_s < r.window_start_s + 0.5 * T ? first : second) += 1.0;
      }
      const bool halves_agree = std::fabs(first - second) <= 3.0 * std::sqrt(std::max(first + second, 1.0));
      r.steady = n >= s.rate_blocks && r.steadiness_p_value >= 0.01 && halves_agree;
    }
  }
  if (s.trajectory_sample > 0 && !r.run.trajectories.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(s.trajectory_dir, ec);
    if (ec) throw RuntimeError("cannot create trajectory_dir " + s.trajectory_dir + ": " + ec.message());
    char tag[64];
    std::snprintf(tag, sizeof tag, "trajectories-u%.4f", u_star);
    const std::string base = (std::filesystem::path(s.trajectory_dir) / tag).string();
    write_trajectories_csv(base + ".csv", r.run.trajectories);
    write_trajectories_vtk(base + ".vtk", r.run.trajectories);
  }
  return r;
}

}  // namespace entrain::dem::experiment
