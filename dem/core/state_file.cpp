// The binary state file (state_io.hpp): config, grains (every column of grains.hpp, in its
// order), pair list with history, wall history, the list's bookkeeping, bonds broken so far and
// the clock. A run resumed from it continues bit-identically (same build, same thread count).
#include <algorithm>
#include <cstring>

#include "dem/core/engine_impl.hpp"
#include "dem/core/state_io.hpp"

namespace entrain::dem {

namespace {

constexpr char kMagic[16] = {'E', 'N', 'T', 'R', 'A', 'I', 'N', '-', 'D', 'E', 'M', '-', 'S', 'T', '1', '\n'};

/// The configuration's fields in file order (IO: StateWriter or StateReader).
template <class IO, class Config>
void config_fields(IO& io, Config& c) {
  io.pod(c.material);
  io.pod(c.box);
  io.pod(c.effects);
  io.pod(c.time_step.fraction);
  io.pod(c.time_step.dt_s);
  io.pod(c.time_step.force);
  io.pod(c.gravity_m_s2);
  io.pod(c.bond_strength_N);
  io.pod(c.skin_m);
  io.pod(c.threads);
}

/// The bookkeeping after the pair list and the wall history, in file order.
template <class IO, class State>
void list_and_clock_fields(IO& io, State& m) {
  io.vec(m.remap);
  io.pod(m.list_n);
  io.pod(m.list_valid);
  io.pod(m.forces_valid);
  io.pod(m.dt);
  io.pod(m.t_c);
  io.pod(m.dt_dirty);
  io.pod(m.skin);
  io.pod(m.time);
  io.pod(m.steps);
  io.vec(m.broken);
  io.pod(m.stats);
}

}  // namespace

void Engine::save_state(const std::string& path) const {
  const Impl& m = *impl_;
  StateWriter w(path);
  w.bytes(kMagic, sizeof kMagic);
  config_fields(w, m.cfg);
  w.pod(m.next_id);
  for_each_column(m.p, [&](const auto& column) { w.vec(column); });
  w.vec(m.ordered_records());
  for (int k = 0; k < 6; ++k) w.vec(m.walls.hist[k]);
  list_and_clock_fields(w, m);
  w.finish();
}

Engine Engine::load_state(const std::string& path) {
  StateReader r(path);
  char magic[sizeof kMagic];
  r.bytes(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw RuntimeError(path + ": not an entrain DEM state file (bad magic)");
  EngineConfig c;
  config_fields(r, c);
  try {
    validate_config(c);
  } catch (const ConfigError& e) {
    throw RuntimeError(path + ": corrupt state file (" + e.what() + ")");
  }
  Engine eng(c);
  Impl& m = *eng.impl_;
  r.pod(m.next_id);
  for_each_column(m.p, [&](auto& column) { r.vec(column); });
  {
    std::vector<Pair> recs;
    r.vec(recs);
    m.pairs.assign(recs);
  }
  for (int k = 0; k < 6; ++k) r.vec(m.walls.hist[k]);
  list_and_clock_fields(r, m);
  r.finish();
  const std::size_t n = m.p.id.size();
  for_each_column(m.p, [&](const auto& column) {
    if (column.size() != n) throw RuntimeError(path + ": corrupt state file (array sizes differ)");
  });
  for (std::size_t k = 0; k < m.pairs.size(); ++k)
    if (const Pair q = m.pairs.get(k);
        q.i < 0 || q.j < 0 || static_cast<std::size_t>(std::max(q.i, q.j)) >= std::max(n, m.list_n))
      throw RuntimeError(path + ": corrupt state file (pair index out of range)");
  for (int k = 0; k < 6; ++k)
    if (m.walls.active[k] && m.walls.hist[k].size() != n)
      throw RuntimeError(path + ": corrupt state file (wall history size)");
  m.reindex();
  if (m.list_valid) {
    m.partition();
    m.find_wall_near(false);
  }
  return eng;
}

}  // namespace entrain::dem
