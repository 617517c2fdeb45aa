// Vectorised per-pair pass of the grain-grain contact kernel (docs/perf/dem.md): for a block of
// listed pairs it gathers the grains' data, computes the pair force, the two torques and the new history, branch-free,
// over the structure-of-arrays pair list; the engine then scatters the results to grains in list
// order. The same body is compiled three times (baseline x86-64, AVX2, AVX-512) in separate
// translation units with -ffp-contract=off and picked at run time: every lane evaluates the
// contact law of dem/contact/ as the scalar reference pass (force_pass.cpp) does, the same
// correctly rounded IEEE operations in the same order, so all variants give bit-identical forces.
#pragma once

#include <cstddef>
#include <cstdint>

#include "dem/contact/law.hpp"

namespace entrain::dem::detail {

/// Inputs and outputs of one block of n pairs. Pair arrays point at the block's first pair.
/// A pass gathers the block's grain data, computes every pair, and adds the forces and torques
/// to the grains in list order, grain i's run summed first (as the scalar kernel sums).
struct PairPassArgs {
  const double* A = nullptr;  ///< per grain: x y z r
  const double* B = nullptr;  ///< per grain: vx vy vz wx wy wz - -
  const std::int32_t* I = nullptr;
  const std::int32_t* J = nullptr;
  double *HX = nullptr, *HY = nullptr, *HZ = nullptr;  ///< tangential history, updated in place
  double* FN = nullptr;                                ///< signed normal force, written
  const double *KN = nullptr, *SQ = nullptr;           ///< k_n and sqrt(m_eff k_n)
  std::size_t n = 0;  ///< at most kMaxPassBlock
  double Lx = 0.0, Ly = 0.0;    ///< periodic lengths
  double hLx = 0.0, hLy = 0.0;  ///< half lengths, +inf on a non-periodic axis
  contact::LawConstants law;  ///< from the material
  double dt = 0.0;
  /// Per pair: force on i (j gets the opposite), and with rotation and friction the torques
  /// on i and on j. Zero for pairs apart.
  double *fx = nullptr, *fy = nullptr, *fz = nullptr;
  double *tix = nullptr, *tiy = nullptr, *tiz = nullptr;
  double *tjx = nullptr, *tjy = nullptr, *tjz = nullptr;
  /// Scratch of the block: kPassRows rows of gs doubles and kPassIndexRows rows of gs indices
  /// (gs >= n, a multiple of 8).
  double* G = nullptr;
  std::int32_t* Gi = nullptr;
  std::size_t gs = 0;
  /// The scatter: F + 8 * g is grain g's line of the thread's buffer (fx fy fz tx ty tz - -);
  /// run carries grain i's running sum from block to block (pairs are sorted by i).
  double* F = nullptr;
  struct Run {
    std::int32_t cur = -1;  ///< the grain whose run is being summed, -1 before the first
    double sum[8] = {0, 0, 0, 0, 0, 0, 0, 0};  ///< fx fy fz tx ty tz, then two zeros
  }* run = nullptr;
};

/// Adds the run's sum to its grain's line and clears the run (after the last block).
inline void flush_run(PairPassArgs::Run& r, double* F) {
  if (r.cur < 0) return;
  double* __restrict fc = F + 8 * static_cast<std::ptrdiff_t>(r.cur);
  for (int c = 0; c < 6; ++c) fc[c] += r.sum[c];
  for (double& v : r.sum) v = 0.0;
  r.cur = -1;
}

/// Rows of scratch a pass needs per pair of its block: the gathered grain data, and (AVX-512)
/// the history of the pairs in contact and their indices.
constexpr std::size_t kPassRows = 26;
constexpr std::size_t kMaxPassBlock = 128;
constexpr std::size_t kPassIndexRows = 2;

using PairPassFn = void (*)(const PairPassArgs&);

enum class PairIsa : int { baseline = 0, avx2 = 1, avx512 = 2 };

/// The pass for an effect set (no bonds: bonded scenes use the scalar kernel) and an ISA.
/// nullptr when that ISA was not compiled in.
PairPassFn pair_pass(PairIsa isa, bool rotation, bool friction);
/// The widest ISA both compiled in and supported by this CPU.
PairIsa best_pair_isa();
const char* pair_isa_name(PairIsa isa);

// One table per translation unit (index: rotation * 2 + friction).
PairPassFn pair_pass_baseline(int code);
PairPassFn pair_pass_avx2(int code);
PairPassFn pair_pass_avx512(int code);

}  // namespace entrain::dem::detail
