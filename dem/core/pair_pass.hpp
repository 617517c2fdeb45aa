// Vectorised per-pair pass of the grain-grain contact kernel (docs/perf/dem.md): for a block of
// listed pairs it gathers the grains' data, computes the pair force, the two torques and the new history, branch-free,
// over the structure-of-arrays pair list; the engine then scatters the results to grains in list
// order. The same body is compiled three times (baseline x86-64, AVX2, AVX-512) in separate
// translation units with -ffp-contract=off and picked at run time: every lane performs the same
// correctly rounded IEEE operations in the same order as the scalar reference kernel in
// engine.cpp, so all variants give bit-identical forces.
#pragma once

#include <cstddef>
#include <cstdint>

namespace entrain::dem::detail {

/// Inputs and outputs of one block of n pairs. Pair arrays point at the block's first pair.
struct PairPassArgs {
  const double* A = nullptr;  ///< per grain: x y z r
  const double* B = nullptr;  ///< per grain: vx vy vz wx wy wz - -
  const std::int32_t* I = nullptr;
  const std::int32_t* J = nullptr;
  double *HX = nullptr, *HY = nullptr, *HZ = nullptr;  ///< tangential history, updated in place
  double* FN = nullptr;                                ///< signed normal force, written
  const double *KN = nullptr, *SQ = nullptr;           ///< k_n and sqrt(m_eff k_n)
  std::size_t n = 0;
  double Lx = 0.0, Ly = 0.0;    ///< periodic lengths
  double hLx = 0.0, hLy = 0.0;  ///< half lengths, +inf on a non-periodic axis
  double two_bn = 0.0, inv_kstar = 0.0, two_bs_sqrt = 0.0, mu = 0.0, dt = 0.0;
  /// Per pair: force on i (j gets the opposite), and with rotation and friction the torques
  /// on i and on j. Zero for pairs apart.
  double *fx = nullptr, *fy = nullptr, *fz = nullptr;
  double *tix = nullptr, *tiy = nullptr, *tiz = nullptr;
  double *tjx = nullptr, *tjy = nullptr, *tjz = nullptr;
  /// Scratch of the block: kPassRows rows of gs doubles (gs >= n).
  double* G = nullptr;
  std::size_t gs = 0;
};

/// Rows of scratch a pass needs per pair of its block (the gathered grain data).
constexpr std::size_t kPassRows = 20;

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
