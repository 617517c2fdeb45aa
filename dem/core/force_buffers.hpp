// Per-thread storage of the force pass: each thread sums its share of the pair list into its
// own buffer over the grain range its pairs touch; the reduction then adds the buffers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "dem/core/engine_types.hpp"

namespace entrain::dem {

/// Cache-line aligned storage: a grain's 8-double line of the force buffer or of the packed
/// state is then one cache line, which the vectorised pass loads and stores whole.
template <class T>
struct LineAllocator {
  using value_type = T;
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const LineAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const LineAllocator<U>&) const noexcept { return false; }
};
using LineVector = std::vector<double, LineAllocator<double>>;

/// Forces accumulated by one thread over the index range [lo, hi).
struct ThreadBuf {
  LineVector f;  ///< 8 doubles per grain of [lo, hi): fx fy fz tx ty tz - -
  std::int32_t lo = 0, hi = 0;
  std::size_t pair_begin = 0, pair_end = 0;
  std::vector<BrokenBond> broken;
  LineVector scratch;  ///< the vectorised pass's per-block results and gathered rows
  std::vector<std::int32_t> iscratch;  ///< and its index rows
};

/// Where a pair kernel adds its forces and records broken bonds.
struct KernelOut {
  double* f;         ///< 8 doubles per grain: fx fy fz tx ty tz - -
  std::int32_t off;  ///< index offset of the buffer
  std::vector<BrokenBond>* broken;
};

/// The record of a bond that broke (or was lost) at the given point.
inline BrokenBond broken_bond(std::uint64_t id_a, std::uint64_t id_b, Vec3 at_m, double time_s,
                              std::int64_t step, BondBreak mode, double force_N = 0.0) {
  BrokenBond bb;
  bb.id_a = id_a;
  bb.id_b = id_b;
  bb.position_m = at_m;
  bb.time_s = time_s;
  bb.step = step;
  bb.mode = mode;
  bb.force_N = force_N;
  return bb;
}

/// Midpoint of grains a and b at positions (X, Y, Z): where a bond lost by separation is recorded.
inline Vec3 midpoint(const double* X, const double* Y, const double* Z, std::size_t a,
                     std::size_t b) {
  return {0.5 * (X[a] + X[b]), 0.5 * (Y[a] + Y[b]), 0.5 * (Z[a] + Z[b])};
}

}  // namespace entrain::dem
