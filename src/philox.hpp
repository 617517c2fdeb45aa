// Philox4x32-10 on plain 32-bit words. Not installed.
#pragma once

#include <cstdint>

namespace entrain::detail {

// Philox4x32-10 on plain words, bit-identical to Random123's philox4x32_R(10, ...) (checked by
// tests/runtime/test_fastmath.cpp); written out so that the fast kernel's loop vectorises.
struct Words {
  uint32_t v0, v1, v2, v3;
};
inline Words philox_words(uint32_t k0, uint32_t k1, uint32_t c0_, uint32_t c1_, uint32_t c2_,
                          uint32_t c3_) {
  // The state is held in 64-bit lanes (each word zero-extended), so that the 32 x 32 -> 64
  // multiply maps to one vpmuludq per 8 lanes and no 32/64-bit shuffles are needed.
  uint64_t c0 = c0_, c1 = c1_, c2 = c2_, c3 = c3_;
#pragma GCC unroll 10
  for (int r = 0; r < 10; ++r) {
    const uint64_t p0 = uint64_t(uint32_t(c0)) * 0xD2511F53ull;
    const uint64_t p1 = uint64_t(uint32_t(c2)) * 0xCD9E8D57ull;
    const uint64_t n0 = (p1 >> 32) ^ c1 ^ k0;
    const uint64_t n2 = (p0 >> 32) ^ c3 ^ k1;
    c1 = p1 & 0xffffffffull;
    c3 = p0 & 0xffffffffull;
    c0 = n0;
    c2 = n2;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  return {uint32_t(c0), uint32_t(c1), uint32_t(c2), uint32_t(c3)};
}

}  // namespace entrain::detail
