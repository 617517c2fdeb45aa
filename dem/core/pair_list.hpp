// The half neighbour list: one entry per grain pair within the cutoff, sorted by (i, j), with
// the contact's history (tangential spring, last normal force) and its stiffness stored with
// the pair.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace entrain::dem {

constexpr std::uint32_t kBonded = 1u;

/// One half-list entry; 64 bytes, one cache line (the state file's record).
struct alignas(64) Pair {
  std::int32_t i = 0, j = 0;
  std::uint32_t flags = 0;
  std::uint32_t pad = 0;
  double hx = 0.0, hy = 0.0, hz = 0.0;  ///< tangential spring displacement, m
  double fn = 0.0;                      ///< signed normal force of the last evaluation, N
  double kn = 0.0;                      ///< normal stiffness, N/m
  double sq = 0.0;                      ///< sqrt(m_eff k_n), kg/s
};
static_assert(sizeof(Pair) == 64, "Pair should stay a 64-byte record (state file layout)");

/// The half list as structure of arrays, so that the vectorised pair pass loads a block of pairs
/// with contiguous vector loads. Pair (above) is the record used by the rebuild, the queries and
/// the state file.
struct PairList {
  std::vector<std::int32_t> i, j;
  std::vector<std::uint32_t> flags;
  std::vector<double> hx, hy, hz;  ///< tangential spring displacement, m
  std::vector<double> fn;          ///< signed normal force of the last evaluation, N
  std::vector<double> kn;          ///< normal stiffness, N/m
  std::vector<double> sq;          ///< sqrt(m_eff k_n), kg/s

  std::size_t size() const { return i.size(); }
  Pair get(std::size_t k) const {
    Pair q;
    q.i = i[k];
    q.j = j[k];
    q.flags = flags[k];
    q.hx = hx[k];
    q.hy = hy[k];
    q.hz = hz[k];
    q.fn = fn[k];
    q.kn = kn[k];
    q.sq = sq[k];
    return q;
  }
  void assign(const std::vector<Pair>& v) {
    const std::size_t n = v.size();
    i.resize(n);
    j.resize(n);
    flags.resize(n);
    for (auto* a : {&hx, &hy, &hz, &fn, &kn, &sq}) a->resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      i[k] = v[k].i;
      j[k] = v[k].j;
      flags[k] = v[k].flags;
      hx[k] = v[k].hx;
      hy[k] = v[k].hy;
      hz[k] = v[k].hz;
      fn[k] = v[k].fn;
      kn[k] = v[k].kn;
      sq[k] = v[k].sq;
    }
  }
  std::vector<Pair> records() const {
    std::vector<Pair> v(size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = get(k);
    return v;
  }
  /// Re-orders the list: entry k becomes the old entry order[k] (order is a permutation).
  void permute(const std::vector<std::size_t>& order) {
    auto apply = [&order](auto& column) {
      auto old = column;
      for (std::size_t k = 0; k < order.size(); ++k) column[k] = old[order[k]];
    };
    apply(i);
    apply(j);
    apply(flags);
    for (auto* a : {&hx, &hy, &hz, &fn, &kn, &sq}) apply(*a);
  }
  void clear_history() {
    for (auto* a : {&hx, &hy, &hz, &fn}) std::fill(a->begin(), a->end(), 0.0);
  }
};

}  // namespace entrain::dem
