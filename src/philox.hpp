// Philox4x32-10 on plain 32-bit words. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(ENTRAIN_NO_CLONES)
#define ENTRAIN_PHILOX_X86 1
#include <immintrin.h>
#endif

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

// One Philox block per id: counter (low word of id, high word of id, c2, c3), key (k0, k1);
// the four output words, zero-extended, to w0..w3. The batch form of philox_words.
using PhiloxBlockFn = void (*)(uint32_t k0, uint32_t k1, uint32_t c2, uint32_t c3, size_t n,
                               const uint64_t* id, uint64_t* w0, uint64_t* w1, uint64_t* w2,
                               uint64_t* w3);

inline void philox_block_generic(uint32_t k0, uint32_t k1, uint32_t c2, uint32_t c3, size_t n,
                                 const uint64_t* id, uint64_t* w0, uint64_t* w1, uint64_t* w2,
                                 uint64_t* w3) {
  for (size_t j = 0; j < n; ++j) {
    const Words a = philox_words(k0, k1, uint32_t(id[j]), uint32_t(id[j] >> 32), c2, c3);
    w0[j] = a.v0;
    w1[j] = a.v1;
    w2[j] = a.v2;
    w3[j] = a.v3;
  }
}

#ifdef ENTRAIN_PHILOX_X86
// GCC 12 vectorises philox_words' 32 x 32 -> 64 products as full 64 x 64 ones (three vpmuludq
// and shifts each); these write the one vpmuludq per product out. vpmuludq reads only the low
// word of each lane, so the high words may hold garbage until the final mask.
__attribute__((target("avx512f"))) inline void philox_block_avx512(
    uint32_t k0, uint32_t k1, uint32_t c2, uint32_t c3, size_t n, const uint64_t* id, uint64_t* w0,
    uint64_t* w1, uint64_t* w2, uint64_t* w3) {
  const __m512i m0 = _mm512_set1_epi64(0xD2511F53), m1 = _mm512_set1_epi64(0xCD9E8D57);
  const __m512i lo = _mm512_set1_epi64(0xffffffff);
  __m512i ka[10], kb[10];
  uint32_t a = k0, b = k1;
  for (int r = 0; r < 10; ++r) {
    ka[r] = _mm512_set1_epi64(int64_t(a));
    kb[r] = _mm512_set1_epi64(int64_t(b));
    a += 0x9E3779B9u;
    b += 0xBB67AE85u;
  }
  const __m512i s2 = _mm512_set1_epi64(int64_t(c2)), s3 = _mm512_set1_epi64(int64_t(c3));
  size_t j = 0;
  for (; j + 8 <= n; j += 8) {
    // The zero-masked forms with an all-ones mask are the plain instructions; the unmasked
    // intrinsics trip GCC 12's -Wmaybe-uninitialized on their undefined pass-through operand.
    const __mmask8 all = 0xff;
    __m512i x0 = _mm512_loadu_si512(id + j);
    __m512i x1 = _mm512_maskz_srli_epi64(all, x0, 32), x2 = s2, x3 = s3;
    for (int r = 0; r < 10; ++r) {
      const __m512i p0 = _mm512_maskz_mul_epu32(all, x0, m0), p1 = _mm512_maskz_mul_epu32(all, x2, m1);
      x0 = _mm512_ternarylogic_epi64(_mm512_maskz_srli_epi64(all, p1, 32), x1, ka[r], 0x96);  // a^b^c
      x2 = _mm512_ternarylogic_epi64(_mm512_maskz_srli_epi64(all, p0, 32), x3, kb[r], 0x96);
      x1 = p1;
      x3 = p0;
    }
    _mm512_storeu_si512(w0 + j, _mm512_and_si512(x0, lo));
    _mm512_storeu_si512(w1 + j, _mm512_and_si512(x1, lo));
    _mm512_storeu_si512(w2 + j, _mm512_and_si512(x2, lo));
    _mm512_storeu_si512(w3 + j, _mm512_and_si512(x3, lo));
  }
  philox_block_generic(k0, k1, c2, c3, n - j, id + j,
                       w0 + j, w1 + j, w2 + j, w3 + j);
}

__attribute__((target("avx2"))) inline void philox_block_avx2(
    uint32_t k0, uint32_t k1, uint32_t c2, uint32_t c3, size_t n, const uint64_t* id, uint64_t* w0,
    uint64_t* w1, uint64_t* w2, uint64_t* w3) {
  const __m256i m0 = _mm256_set1_epi64x(0xD2511F53), m1 = _mm256_set1_epi64x(0xCD9E8D57);
  const __m256i lo = _mm256_set1_epi64x(0xffffffff);
  __m256i ka[10], kb[10];
  uint32_t a = k0, b = k1;
  for (int r = 0; r < 10; ++r) {
    ka[r] = _mm256_set1_epi64x(int64_t(a));
    kb[r] = _mm256_set1_epi64x(int64_t(b));
    a += 0x9E3779B9u;
    b += 0xBB67AE85u;
  }
  const __m256i s2 = _mm256_set1_epi64x(int64_t(c2)), s3 = _mm256_set1_epi64x(int64_t(c3));
  size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    __m256i x0 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(id + j));
    __m256i x1 = _mm256_srli_epi64(x0, 32), x2 = s2, x3 = s3;
    for (int r = 0; r < 10; ++r) {
      const __m256i p0 = _mm256_mul_epu32(x0, m0), p1 = _mm256_mul_epu32(x2, m1);
      x0 = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p1, 32), x1), ka[r]);
      x2 = _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p0, 32), x3), kb[r]);
      x1 = p1;
      x3 = p0;
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w0 + j), _mm256_and_si256(x0, lo));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w1 + j), _mm256_and_si256(x1, lo));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w2 + j), _mm256_and_si256(x2, lo));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(w3 + j), _mm256_and_si256(x3, lo));
  }
  philox_block_generic(k0, k1, c2, c3, n - j, id + j,
                       w0 + j, w1 + j, w2 + j, w3 + j);
}
#endif

// The widest form this CPU runs; all give the same words.
inline PhiloxBlockFn philox_block_for_cpu() {
#ifdef ENTRAIN_PHILOX_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return philox_block_avx512;
  if (__builtin_cpu_supports("avx2")) return philox_block_avx2;
#endif
  return philox_block_generic;
}

}  // namespace entrain::detail
