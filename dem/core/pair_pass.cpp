// Run-time choice of the pair pass: the widest ISA compiled in that this CPU supports.
#include "dem/core/pair_pass.hpp"

namespace entrain::dem::detail {

namespace {
bool cpu_has(PairIsa isa) {
#if defined(__x86_64__) || defined(__i386__)
  switch (isa) {
    case PairIsa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
    case PairIsa::avx2: return __builtin_cpu_supports("avx2");
    default: return true;
  }
#else
  return isa == PairIsa::baseline;
#endif
}
}  // namespace

PairPassFn pair_pass(PairIsa isa, bool rotation, bool friction) {
  const int code = (rotation ? 2 : 0) | (friction ? 1 : 0);
  if (!cpu_has(isa)) return nullptr;
  switch (isa) {
    case PairIsa::avx512: return pair_pass_avx512(code);
    case PairIsa::avx2: return pair_pass_avx2(code);
    default: return pair_pass_baseline(code);
  }
}

PairIsa best_pair_isa() {
  static const PairIsa best = cpu_has(PairIsa::avx512) ? PairIsa::avx512
                              : cpu_has(PairIsa::avx2) ? PairIsa::avx2
                                                       : PairIsa::baseline;
  return best;
}

const char* pair_isa_name(PairIsa isa) {
  switch (isa) {
    case PairIsa::avx512: return "avx512";
    case PairIsa::avx2: return "avx2";
    default: return "baseline";
  }
}

}  // namespace entrain::dem::detail
