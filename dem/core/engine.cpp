// The DEM engine's public face (engine.hpp) and its grain bookkeeping: adding and removing
// grains, the id map, and the setters. The engine's state and the files holding its other rooms
// are listed in engine_impl.hpp; docs/physics.md states the contact law, docs/perf/dem.md the
// performance design.
#include "dem/core/engine.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "common/constants.hpp"
#include "dem/core/engine_impl.hpp"

namespace entrain::dem {

Engine::Impl::Impl(const EngineConfig& c) : cfg(c) {
  validate_config(cfg);
  walls.setup(cfg.box, p.size());
}

detail::PairIsa Engine::Impl::isa() const {
  switch (kernel) {
    case PairKernel::baseline: return detail::PairIsa::baseline;
    case PairKernel::avx2: return detail::PairIsa::avx2;
    case PairKernel::avx512: return detail::PairIsa::avx512;
    default: return detail::best_pair_isa();
  }
}

int Engine::Impl::thread_count() const {
#ifdef _OPENMP
  return cfg.threads > 0 ? cfg.threads : omp_get_max_threads();
#else
  return 1;
#endif
}

// ---- grains --------------------------------------------------------------------------------

std::size_t Engine::Impl::find(std::uint64_t id) const {
  auto it = index.find(id);
  if (it == index.end()) throw ConfigError("unknown grain id " + std::to_string(id));
  return it->second;
}

void Engine::Impl::invalidate() {
  list_valid = false;
  forces_valid = false;
  walls.near_valid = false;
}

void Engine::Impl::reindex() {
  index.clear();
  for (std::size_t i = 0; i < p.size(); ++i) index[p.id[i]] = i;
}

namespace {

void check_grain(const GrainInit& g) {
  if (!(g.radius_m > 0.0) || !std::isfinite(g.radius_m) || g.radius_m > 1.0)
    throw ConfigError("grain radius_m must be in (0, 1], got " + std::to_string(g.radius_m));
  const Vec3 vals[3] = {g.position_m, g.velocity_m_s, g.angular_velocity_rad_s};
  for (const Vec3& v : vals)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw ConfigError("grain position_m, velocity_m_s and angular_velocity_rad_s must be finite");
}

/// A new grain's row: a frozen grain starts at rest, and without rotation without spin.
GrainRow grain_row(const GrainInit& g, std::uint64_t id, double density_kg_m3, bool rotation) {
  GrainRow r;
  const double d = 2.0 * g.radius_m;
  r.id = id;
  r.radius = g.radius_m;
  r.mass = common::sphere_mass_kg(density_kg_m3, d);
  r.inv_mass = 1.0 / r.mass;
  r.inertia = r.mass * d * d / 10.0;  // solid sphere (Eq. 2)
  r.inv_inertia = 1.0 / r.inertia;
  r.x = r.x_ref = g.position_m.x;
  r.y = r.y_ref = g.position_m.y;
  r.z = r.z_ref = g.position_m.z;
  const bool fr = g.frozen;
  r.vx = fr ? 0.0 : g.velocity_m_s.x;
  r.vy = fr ? 0.0 : g.velocity_m_s.y;
  r.vz = fr ? 0.0 : g.velocity_m_s.z;
  const bool rot = rotation && !fr;
  r.wx = rot ? g.angular_velocity_rad_s.x : 0.0;
  r.wy = rot ? g.angular_velocity_rad_s.y : 0.0;
  r.wz = rot ? g.angular_velocity_rad_s.z : 0.0;
  r.frozen = fr ? 1 : 0;
  return r;
}

}  // namespace

std::uint64_t Engine::Impl::add(const GrainInit& g) {
  check_grain(g);
  std::uint64_t id = g.id;
  if (id == 0) id = next_id;
  if (index.count(id)) throw ConfigError("grain id " + std::to_string(id) + " is already used");
  next_id = std::max(next_id, id + 1);
  index[id] = p.size();
  push_row(p, grain_row(g, id, cfg.material.density_kg_m3, cfg.effects.rotation));
  walls.push_grain();
  invalidate();
  dt_dirty = true;
  return id;
}

void Engine::Impl::remove(const std::vector<std::uint64_t>& ids) {
  if (ids.empty()) return;
  const std::size_t n = p.size();
  std::vector<std::int64_t> to(n, 0);
  for (std::uint64_t id : ids) to[find(id)] = -1;
  std::int64_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (to[i] >= 0) to[i] = k++;
  // Bonds of removed grains are broken (removal).
  if (cfg.effects.bonds) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const Pair q = pairs.get(k);
      if (!(q.flags & kBonded)) continue;
      const std::int64_t a = list_index(q.i), b = list_index(q.j);
      if (a < 0 || b < 0) continue;
      if (to[a] >= 0 && to[b] >= 0) continue;
      const Vec3 mid = midpoint(p.x.data(), p.y.data(), p.z.data(), a, b);
      broken.push_back(broken_bond(p.id[a], p.id[b], mid, time, steps, BondBreak::removal));
    }
  }
  // Compose the list->current map with this removal.
  if (remap.empty()) {
    remap.resize(list_n);
    std::iota(remap.begin(), remap.end(), 0);
  }
  for (auto& r : remap)
    if (r >= 0) r = (static_cast<std::size_t>(r) < n) ? to[r] : -1;
  for_each_column(p, [&](auto& column) { compact(column, to); });
  walls.compact(to);
  reindex();
  invalidate();
  dt_dirty = true;
}

std::int64_t Engine::Impl::list_index(std::int32_t k) const {
  if (remap.empty()) return static_cast<std::size_t>(k) < p.size() ? k : -1;
  return static_cast<std::size_t>(k) < remap.size() ? remap[k] : -1;
}

// ---- Engine ----------------------------------------------------------------------------------

Engine::Engine(const EngineConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) { impl_->owner = this; }
Engine::~Engine() = default;
Engine::Engine(Engine&& o) noexcept : impl_(std::move(o.impl_)) {
  if (impl_) impl_->owner = this;
}
Engine& Engine::operator=(Engine&& o) noexcept {
  impl_ = std::move(o.impl_);
  if (impl_) impl_->owner = this;
  return *this;
}

std::uint64_t Engine::add_grain(const GrainInit& g) { return impl_->add(g); }
void Engine::remove_grain(std::uint64_t id) { impl_->remove({id}); }
void Engine::remove_grains(const std::vector<std::uint64_t>& ids) { impl_->remove(ids); }
bool Engine::contains(std::uint64_t id) const { return impl_->index.count(id) != 0; }
std::size_t Engine::index_of(std::uint64_t id) const { return impl_->find(id); }

void Engine::set_frozen(std::uint64_t id, bool frozen) {
  const std::size_t i = impl_->find(id);
  auto& p = impl_->p;
  if (p.frozen[i] != (frozen ? 1 : 0)) impl_->rest_dirty = true;
  p.frozen[i] = frozen ? 1 : 0;
  if (frozen) p.vx[i] = p.vy[i] = p.vz[i] = p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
}

void Engine::set_position(std::uint64_t id, Vec3 v) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw ConfigError("set_position: position_m must be finite");
  const std::size_t i = impl_->find(id);
  impl_->p.x[i] = v.x;
  impl_->p.y[i] = v.y;
  impl_->p.z[i] = v.z;
  impl_->invalidate();
}

void Engine::set_velocity(std::uint64_t id, Vec3 v) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw ConfigError("set_velocity: velocity_m_s must be finite");
  const std::size_t i = impl_->find(id);
  auto& p = impl_->p;
  if (p.frozen[i]) return;
  p.vx[i] = v.x;
  p.vy[i] = v.y;
  p.vz[i] = v.z;
}

void Engine::set_angular_velocity(std::uint64_t id, Vec3 w) {
  if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
    throw ConfigError("set_angular_velocity: angular_velocity_rad_s must be finite");
  const std::size_t i = impl_->find(id);
  auto& p = impl_->p;
  if (p.frozen[i] || !impl_->cfg.effects.rotation) return;
  p.wx[i] = w.x;
  p.wy[i] = w.y;
  p.wz[i] = w.z;
}

void Engine::zero_velocities() {
  auto& p = impl_->p;
  for (auto* v : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(v->begin(), v->end(), 0.0);
}

double Engine::relax_overlaps(double max_fraction, int max_iterations) {
  if (!(max_fraction > 0.0) || max_fraction > 1.0)
    throw ConfigError("relax_overlaps: max_overlap_fraction must be in (0, 1]");
  if (max_iterations < 1) throw ConfigError("relax_overlaps: max_iterations must be >= 1");
  Impl& m = *impl_;
  auto& p = m.p;
  double worst = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    if (m.dt_dirty) m.update_dt();
    m.rebuild(false);
    worst = 0.0;
    std::vector<double> dx(p.size(), 0.0), dy(p.size(), 0.0), dz(p.size(), 0.0);
    for (std::size_t k = 0; k < m.pairs.size(); ++k) {
      const Pair q = m.pairs.get(k);
      double n3[3];
      const double ov = m.pair_gap_overlap(q.i, q.j, n3);
      const double dmin = 2.0 * std::min(p.radius[q.i], p.radius[q.j]);
      worst = std::max(worst, ov / dmin);
      if (ov <= max_fraction * dmin) continue;
      // Move each free grain by half the excess (all of it if the partner is frozen); the
      // Jacobi sweep may under-correct clusters, hence the iterations.
      const double excess = ov - 0.5 * max_fraction * dmin;
      const bool fi = p.frozen[q.i], fj = p.frozen[q.j];
      if (fi && fj) continue;
      const double si = fi ? 0.0 : (fj ? 1.0 : 0.5), sj = fj ? 0.0 : (fi ? 1.0 : 0.5);
      dx[q.i] -= si * excess * n3[0];
      dy[q.i] -= si * excess * n3[1];
      dz[q.i] -= si * excess * n3[2];
      dx[q.j] += sj * excess * n3[0];
      dy[q.j] += sj * excess * n3[1];
      dz[q.j] += sj * excess * n3[2];
    }
    if (worst <= max_fraction) break;
    // Half steps: a grain pushed by several partners at once would overshoot with full ones.
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += 0.5 * dx[i];
      p.y[i] += 0.5 * dy[i];
      p.z[i] += 0.5 * dz[i];
    }
  }
  m.pairs.clear_history();
  m.invalidate();
  return worst;
}

const ParticleStore& Engine::particles() const { return impl_->p; }
std::size_t Engine::size() const { return impl_->p.size(); }

void Engine::add_external_force(std::shared_ptr<ExternalForce> f) {
  if (!f) throw ConfigError("add_external_force: null hook");
  impl_->externals.push_back(std::move(f));
}
void Engine::clear_external_forces() { impl_->externals.clear(); }
void Engine::add_observer(std::shared_ptr<StepObserver> o) {
  if (!o) throw ConfigError("add_observer: null observer");
  impl_->observers.push_back(std::move(o));
}
void Engine::clear_observers() { impl_->observers.clear(); }

void Engine::step() { impl_->step(); }
void Engine::run(std::int64_t n) {
  if (n < 0) throw ConfigError("run: steps must be >= 0, got " + std::to_string(n));
  for (std::int64_t k = 0; k < n; ++k) impl_->step();
}
double Engine::time_s() const { return impl_->time; }
std::int64_t Engine::step_count() const { return impl_->steps; }
double Engine::dt_s() const {
  if (impl_->dt_dirty) impl_->update_dt();
  return impl_->dt;
}
double Engine::contact_time_s() const {
  if (impl_->dt_dirty) impl_->update_dt();
  return impl_->t_c;
}
const EngineConfig& Engine::config() const { return impl_->cfg; }

void Engine::set_effects(const Effects& e) {
  Impl& m = *impl_;
  const bool bonds_off = m.cfg.effects.bonds && !e.bonds;
  m.cfg.effects = e;
  if (!e.rotation)
    for (auto* v : {&m.p.wx, &m.p.wy, &m.p.wz}) std::fill(v->begin(), v->end(), 0.0);
  if (bonds_off)
    for (auto& f : m.pairs.flags) f &= ~kBonded;
  m.forces_valid = false;
}

void Engine::set_gravity(Vec3 g) {
  EngineConfig c = impl_->cfg;
  c.gravity_m_s2 = g;
  validate_config(c);
  impl_->cfg.gravity_m_s2 = g;
  impl_->forces_valid = false;
}

void Engine::set_time_step(const TimeStepRule& r) {
  EngineConfig c = impl_->cfg;
  c.time_step = r;
  validate_config(c);
  impl_->cfg.time_step = r;
  impl_->dt_dirty = true;
}

}  // namespace entrain::dem
