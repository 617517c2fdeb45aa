// Resting pairs (Engine::set_skip_resting_pairs): a pair of two frozen grains has a constant
// force (fixed overlap, zero relative velocity so no damping and no spring increment v_t dt, a
// bond's load fixed), so it is evaluated once when the split changes and its force is carried
// in a per-grain column; the pair kernel runs over the active pairs only. Both parts keep
// their history, so nothing is lost when a grain thaws or the list is rebuilt.
#include <algorithm>
#include <cstdint>

#include "dem/core/engine_impl.hpp"
#include "dem/core/parallel.hpp"

namespace entrain::dem {

namespace {

std::uint64_t pair_key(std::int32_t i, std::int32_t j) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
         static_cast<std::uint32_t>(j);
}

/// The order that merges the two (i, j)-sorted parts [0, mid) and [mid, n) of the list.
std::vector<std::size_t> merged_order(const PairList& P, std::size_t mid) {
  const std::size_t n = P.size();
  std::vector<std::size_t> order;
  order.reserve(n);
  std::size_t a = 0, b = mid;
  while (a < mid || b < n) {
    const bool take_a =
        b >= n || (a < mid && pair_key(P.i[a], P.j[a]) < pair_key(P.i[b], P.j[b]));
    order.push_back(take_a ? a++ : b++);
  }
  return order;
}

}  // namespace

void Engine::Impl::merge_pairs() {
  const std::size_t mid = std::min(n_active, pairs.size());
  if (mid < pairs.size()) pairs.permute(merged_order(pairs, mid));
  n_active = pairs.size();
}

void Engine::Impl::split_pairs() {
  merge_pairs();
  const std::size_t np = pairs.size();
  std::vector<std::size_t> order;
  order.reserve(np);
  for (int resting = 0; resting < 2; ++resting)
    for (std::size_t k = 0; k < np; ++k) {
      const bool rest = p.frozen[pairs.i[k]] && p.frozen[pairs.j[k]];
      if (rest == (resting == 1)) order.push_back(k);
    }
  std::size_t active = 0;
  for (std::size_t k = 0; k < np; ++k) active += !(p.frozen[pairs.i[k]] && p.frozen[pairs.j[k]]);
  if (active < np) pairs.permute(order);
  n_active = active;
  partition();
}

std::vector<Pair> Engine::Impl::ordered_records() const {
  std::vector<Pair> v = pairs.records();
  const std::size_t mid = skip_resting ? std::min(n_active, v.size()) : v.size();
  if (mid < v.size()) {
    const std::vector<std::size_t> order = merged_order(pairs, mid);
    std::vector<Pair> w(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) w[k] = v[order[k]];
    v.swap(w);
  }
  return v;
}

void Engine::Impl::add_resting_forces() {
  const std::size_t n = p.size();
  const double* __restrict r = rest_f.data();
  const int T = static_cast<int>(tbuf.size());
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1 && n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.frozen[i]) continue;  // only frozen grains have resting pairs
    const double* f = r + 8 * i;
    p.fx[i] += f[0];
    p.fy[i] += f[1];
    p.fz[i] += f[2];
    p.tx[i] += f[3];
    p.ty[i] += f[4];
    p.tz[i] += f[5];
  }
}

// ---- Engine ----------------------------------------------------------------------------------

void Engine::set_skip_resting_pairs(bool on) {
  Impl& m = *impl_;
  if (on == m.skip_resting) return;
  if (!on) m.merge_pairs();
  m.skip_resting = on;
  m.n_active = m.pairs.size();
  m.rest_dirty = true;
  if (m.list_valid) m.partition();
}

bool Engine::skip_resting_pairs() const { return impl_->skip_resting; }

}  // namespace entrain::dem
