#include "dem/experiment/path_lengths.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace entrain::dem::experiment {

void PathLengths::sync(const ParticleStore& p) {
  const std::size_t n = p.size();
  if (n == ids_.size() && std::equal(ids_.begin(), ids_.end(), p.id.begin())) return;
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
}

void PathLengths::after_step(const Engine& engine) {
  const ParticleStore& p = engine.particles();
  const double dt = engine.dt_s();  // the step just taken
  sync(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i]) continue;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (v2 > 0.0) len_[i] += std::sqrt(v2) * dt;
  }
}

}  // namespace entrain::dem::experiment
