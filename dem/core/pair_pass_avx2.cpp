// The pair pass compiled for the avx2 ISA (flags in dem/CMakeLists.txt); body in pair_pass_body.hpp.
#include "dem/core/pair_pass.hpp"

#include <immintrin.h>

namespace entrain::dem::detail {
namespace {
#include "dem/core/pair_pass_body.hpp"
}  // namespace

PairPassFn pair_pass_avx2(int code) { return pass_table(code); }

}  // namespace entrain::dem::detail
