// Philox4x32-10 on plain 32-bit words. Not installed.
#pragma once

#include <cstdint>

namespace entrain::detail {

// Philox4x32-10 on plain words, bit-identical to Random123's philox4x32_R(10, ...) (checked by
// tests/runtime/test_fastmath.cpp); written out so that the fast kernel's loop vectorises.
struct Words {
  uint32_t v0, v1, v2, v3;
};
inline Words philox_words(uint32_t k0, uint32_t k1, uint32_t c0, uint32_t c1, uint32_t c2,
                          uint32_t c3) {
#pragma GCC unroll 10
  for (int r = 0; r < 10; ++r) {
    const uint64_t p0 = uint64_t(0xD2511F53u) * c0;
    const uint64_t p1 = uint64_t(0xCD9E8D57u) * c2;
    const uint32_t n0 = uint32_t(p1 >> 32) ^ c1 ^ k0;
    const uint32_t n2 = uint32_t(p0 >> 32) ^ c3 ^ k1;
    c1 = uint32_t(p1);
    c3 = uint32_t(p0);
    c0 = n0;
    c2 = n2;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  return {c0, c1, c2, c3};
}

}  // namespace entrain::detail
