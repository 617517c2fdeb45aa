#include "dem/bed/bed_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "common/constants.hpp"
#include "common/field_ranges.hpp"
#include "common/range.hpp"
#include "dem/bed/bed_ranges.hpp"
#include "dem/core/error.hpp"

namespace entrain::dem::bed {

namespace {

// Uniform double in [0, 1) from the 53 high bits: the same sequence on every platform
// (std::uniform_real_distribution is implementation-defined).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Random non-overlapping insertion in a box periodic in x and y (overlap checked across the
// periodic faces), using a cell grid of size d.
std::vector<GrainInit> random_grains(const BedSpec& s, double lx, double ly, double z_lo,
                                     double z_hi) {
  const double d = s.diameter_m, r = 0.5 * d;
  std::mt19937_64 rng(s.seed);
  const int nx = std::max(1, static_cast<int>(lx / d)), ny = std::max(1, static_cast<int>(ly / d));
  const int nz = std::max(1, static_cast<int>((z_hi - z_lo) / d) + 1);
  const double cx = lx / nx, cy = ly / ny;
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx) * ny * nz);
  std::vector<GrainInit> out;
  out.reserve(static_cast<std::size_t>(s.grain_count));
  const std::int64_t max_tries = 200 * s.grain_count + 10000;
  std::int64_t tries = 0;
  while (static_cast<std::int64_t>(out.size()) < s.grain_count) {
    if (++tries > max_tries)
      throw ConfigError("bed.grain_count: " + std::to_string(s.grain_count) +
                        " grains do not fit the insertion region (placed " +
                        std::to_string(out.size()) + "); enlarge box_z_d or insert_height_d");
    const double x = uniform01(rng) * lx, y = uniform01(rng) * ly;
    const double z = z_lo + uniform01(rng) * (z_hi - z_lo);
    const int ci = std::min(nx - 1, static_cast<int>(x / cx));
    const int cj = std::min(ny - 1, static_cast<int>(y / cy));
    const int ck = std::min(nz - 1, static_cast<int>((z - z_lo) / d));
    bool ok = true;
    for (int dk = -1; dk <= 1 && ok; ++dk) {
      const int kk = ck + dk;
      if (kk < 0 || kk >= nz) continue;
      for (int dj = -1; dj <= 1 && ok; ++dj) {
        const int jj = ((cj + dj) % ny + ny) % ny;
        for (int di = -1; di <= 1 && ok; ++di) {
          const int ii = ((ci + di) % nx + nx) % nx;
          for (std::size_t j : cells[(static_cast<std::size_t>(kk) * ny + jj) * nx + ii]) {
            double dx = x - out[j].position_m.x, dy = y - out[j].position_m.y;
            const double dz = z - out[j].position_m.z;
            dx -= lx * std::round(dx / lx);
            dy -= ly * std::round(dy / ly);
            if (dx * dx + dy * dy + dz * dz < d * d) {
              ok = false;
              break;
            }
          }
        }
      }
    }
    if (!ok) continue;
    GrainInit g;
    g.radius_m = r;
    g.position_m = {x, y, z};
    cells[(static_cast<std::size_t>(ck) * ny + cj) * nx + ci].push_back(out.size());
    out.push_back(g);
  }
  return out;
}

// v_max over the grains whose centre is more than 1 d above the floor. A grain in a void of the
// floor layer can roll on the flat wall for ever (the contact law has no rolling resistance), so
// the seed's v_max criterion would never be met; those grains lie far below the surface the
// experiment acts on (docs/physics.md (part 2), "calm").
double max_speed_above_floor_layer(const Engine& e, double d) {
  const ParticleStore& p = e.particles();
  const double z_floor = e.config().box.lo.z + d;
  double v2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.z[i] <= z_floor) continue;
    v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  }
  return std::sqrt(v2);
}

// `steps` steps; with sleeping grains, step by step with the sleep rule after each step.
// Returns the particle-steps (grains integrated, summed over the steps).
double run_steps(Engine& e, std::int64_t steps, GrainSleep* sleep) {
  if (!sleep) {
    e.run(steps);
    return static_cast<double>(e.size()) * static_cast<double>(steps);
  }
  double particle_steps = 0.0;
  const std::vector<std::uint8_t>& frozen = e.particles().frozen;
  for (std::int64_t k = 0; k < steps; ++k) {
    particle_steps += static_cast<double>(std::count(frozen.begin(), frozen.end(), 0));
    e.step();
    sleep->update(e, e.time_s());
  }
  return particle_steps;
}

// Runs until v_max / sqrt(g d) < threshold, not before min_time_s. Returns the time taken.
// Sleeping grains count at speed 0 (they are at rest by the sleep rule, far below threshold).
double calm(Engine& e, const BedSpec& s, double min_time_s, const std::string& stage,
            const ProgressFn& progress, BedStats& st, GrainSleep* sleep) {
  const double v_ref = std::sqrt(s.gravity_m_s2 * s.diameter_m);
  const double t0 = e.time_s();
  const std::int64_t chunk = 100;
  for (;;) {
    st.particle_steps += run_steps(e, chunk, sleep);
    st.steps += chunk;
    const double t = e.time_s() - t0;
    const double ratio = max_speed_above_floor_layer(e, s.diameter_m) / v_ref;
    if (progress) progress({stage, t, s.max_calm_time_s});
    if (t >= min_time_s && ratio < s.calm_threshold) return t;
    if (t > s.max_calm_time_s)
      throw RuntimeError("bed: " + stage + " not calm after " + std::to_string(t) +
                         " s (v_max / sqrt(g d) = " + std::to_string(ratio) + ", threshold " +
                         std::to_string(s.calm_threshold) + "); raise bed.max_calm_time_s");
  }
}

void trim(Engine& e, double h0, BedStats& st, GrainSleep* sleep) {
  const ParticleStore& p = e.particles();
  std::vector<std::uint64_t> ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.z[i] + p.radius[i] > h0) ids.push_back(p.id[i]);
  if (sleep)
    for (std::uint64_t id : ids) sleep->forget(id);  // a trimmed sleeper leaves the engine
  st.trimmed_total += static_cast<std::int64_t>(ids.size());
  if (!ids.empty()) e.remove_grains(ids);
}

}  // namespace

void validate_bed_spec(const BedSpec& s) {
  using common::check_range;
  using common::Range;
  try {
    check_range("bed.diameter_m", s.diameter_m, common::ranges::kDiameter_m, "m");
    check_range("bed.box_x_d", s.box_x_d, ranges::kBoxSide_d);
    check_range("bed.box_y_d", s.box_y_d, ranges::kBoxSide_d);
    check_range("bed.box_z_d", s.box_z_d, ranges::kBoxSide_d);
    check_range("bed.grain_count", static_cast<double>(s.grain_count), ranges::kGrainCount);
    check_range("bed.h0_d", s.h0_d, Range::open_closed(ranges::kH0_d.lo, s.box_z_d));
    check_range("bed.trims", s.trims, ranges::kTrims);
    check_range("bed.calm_threshold", s.calm_threshold, ranges::kCalmThreshold);
    check_range("bed.dt_fraction", s.dt_fraction, ranges::kDtFraction);
    if (s.insert_height_d != 0.0)
      check_range("bed.insert_height_d", s.insert_height_d,
                  Range::closed(ranges::kMinInsertHeight_d, s.box_z_d));
    check_range("bed.max_calm_time_s", s.max_calm_time_s, ranges::kMaxCalmTime_s, "s");
    check_range("bed.gravity_m_s2", s.gravity_m_s2, ranges::kGravity_m_s2, "m/s^2");
    check_range("bed.threads", s.threads, ranges::kThreads);
    validate_sleep_settings(s.sleep, "bed.sleep");
  } catch (const common::FieldError& e) {
    throw ConfigError(e.what());
  }
}

EngineConfig bed_engine_config(const BedSpec& s) {
  EngineConfig c;
  c.material = s.material;
  const double d = s.diameter_m;
  c.box.lo = {0.0, 0.0, 0.0};
  c.box.hi = {s.box_x_d * d, s.box_y_d * d, s.box_z_d * d};
  c.box.x_lo = c.box.x_hi = c.box.y_lo = c.box.y_hi = Boundary::periodic;
  c.box.z_lo = Boundary::wall;  // the floor: grains rest on it (Sec. 2.4 "reflective" read as
  c.box.z_hi = Boundary::reflect;  // a contact wall at the bottom, specular at the top)
  c.effects.gravity = true;
  c.effects.rotation = true;
  c.effects.friction = true;
  c.effects.bonds = false;
  c.effects.external_forces = false;
  c.time_step.fraction = s.dt_fraction;
  c.gravity_m_s2 = {0.0, 0.0, -s.gravity_m_s2};
  c.threads = s.threads;
  return c;
}

Packing packing_of(const Engine& e) {
  const ParticleStore& p = e.particles();
  Packing k;
  k.lx_m = e.config().box.hi.x - e.config().box.lo.x;
  k.ly_m = e.config().box.hi.y - e.config().box.lo.y;
  const double z0 = e.config().box.lo.z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    k.x.push_back(p.x[i] - e.config().box.lo.x);
    k.y.push_back(p.y[i] - e.config().box.lo.y);
    k.z.push_back(p.z[i] - z0);
    k.r.push_back(p.radius[i]);
  }
  return k;
}

void measure(const Packing& p, double z_lo, double z_hi, double& porosity, double& coordination) {
  porosity = 1.0 - solid_fraction(p, z_lo, z_hi);
  coordination = mean_coordination(p, z_lo, z_hi);
}

Engine build_bed(const BedSpec& s, BedStats& st, const ProgressFn& progress) {
  validate_bed_spec(s);
  const auto wall0 = std::chrono::steady_clock::now();
  st = BedStats{};
  const double d = s.diameter_m;
  const EngineConfig cfg = bed_engine_config(s);
  const double lx = cfg.box.hi.x, ly = cfg.box.hi.y, lz = cfg.box.hi.z;
  const double z_top = s.insert_height_d > 0.0 ? s.insert_height_d * d : lz - 0.5 * d;
  Engine e(cfg);
  for (const GrainInit& g : random_grains(s, lx, ly, 0.5 * d, z_top)) e.add_grain(g);
  std::optional<GrainSleep> sleep;
  if (s.sleep.enabled) sleep.emplace(sleep_rule(s.sleep, d, s.gravity_m_s2), e);
  GrainSleep* z = sleep ? &*sleep : nullptr;

  // Step 1: free fall; calm not before the free-fall time from the top of the insertion.
  const double t_fall = std::sqrt(2.0 * z_top / s.gravity_m_s2);
  calm(e, s, t_fall, "bed: deposit", progress, st, z);
  Packing first = packing_of(e);
  st.surface_first_calm_m = surface_height(first, d);
  // Bulk of the untrimmed deposit: [2 d, 6 d], or up to 2 d below a thinner deposit's surface.
  const double top_first = std::max(3.0 * d, std::min(6.0 * d, st.surface_first_calm_m - 2.0 * d));
  measure(first, 2.0 * d, top_first, st.porosity_untrimmed, st.coordination_untrimmed);

  // Step 2: trim at H0 and re-calm, `trims` times.
  st.h0_m = s.h0_d * d;
  if (s.h0_rule == H0Rule::from_bed) st.h0_m = std::min(st.h0_m, st.surface_first_calm_m - d);
  if (!(st.h0_m > 3.0 * d))
    throw RuntimeError("bed: the deposit is too thin (surface at " +
                       std::to_string(st.surface_first_calm_m / d) +
                       " d); raise bed.grain_count");
  const double t_settle = 2.0 * std::sqrt(d / s.gravity_m_s2);
  for (int k = 0; k < s.trims; ++k) {
    trim(e, st.h0_m, st, z);
    calm(e, s, t_settle, "bed: re-calm " + std::to_string(k + 1), progress, st, z);
  }
  if (sleep) sleep->release(e);  // the built bed: every grain awake, as without sleep
  e.zero_velocities();

  // Step 3: measured porosity and H_bed = H0 - p d.
  const Packing fin = packing_of(e);
  // Bulk slab: 2 d clear of the floor's wall layer and of the trimmed surface (at least 1 d).
  measure(fin, 2.0 * d, std::max(st.h0_m - 2.0 * d, 3.0 * d), st.porosity, st.coordination);
  st.h_bed_m = st.h0_m - st.porosity * d;
  st.grains = static_cast<std::int64_t>(e.size());
  for (double r : fin.r) st.solid_volume_m3 += 4.0 / 3.0 * common::kPi * r * r * r;
  st.simulated_time_s = e.time_s();
  st.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return e;
}

}  // namespace entrain::dem::bed
