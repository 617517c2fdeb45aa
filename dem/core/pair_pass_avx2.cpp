// The pair pass compiled for the avx2 ISA (flags in dem/CMakeLists.txt); body in pair_pass_body.hpp.
#include "dem/core/pair_pass.hpp"

#if defined(__AVX2__) || defined(__AVX512F__)  // the flags of dem/CMakeLists.txt (x86 only)
#include <immintrin.h>
#endif

namespace entrain::dem::detail {
namespace {
#include "dem/core/pair_pass_body.hpp"
}  // namespace

PairPassFn pair_pass_avx2(int code) { return pass_table(code); }

}  // namespace entrain::dem::detail
