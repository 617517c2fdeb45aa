// The pair pass compiled for the avx512 ISA (flags in dem/CMakeLists.txt); body in pair_pass_body.hpp.
#include "dem/core/pair_pass.hpp"

// GCC 12 warns that the pass-through operand of its AVX-512 shuffle and insert intrinsics
// (_mm512_undefined_pd, self-initialised by design) is or may be used uninitialised once they
// are inlined here (GCC bug 105593); with an all-ones mask the operand is never read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#if defined(__AVX2__) || defined(__AVX512F__)  // the flags of dem/CMakeLists.txt (x86 only)
#include <immintrin.h>
#endif

namespace entrain::dem::detail {
namespace {
#include "dem/core/pair_pass_body.hpp"
}  // namespace

PairPassFn pair_pass_avx512(int code) { return pass_table(code); }

}  // namespace entrain::dem::detail
