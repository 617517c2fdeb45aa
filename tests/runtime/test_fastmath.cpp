// White-box checks of the private building blocks: the plain-word Philox equals Random123's,
// and the fast transforms' accuracy on the ranges the sampler feeds them.
#include <gtest/gtest.h>

#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "src/fastmath.hpp"
#include "src/philox.hpp"

namespace {

namespace fm = entrain::detail::fast;

TEST(Philox, PlainWordsEqualRandom123) {
  uint64_t x = 0x0123456789abcdefULL;
  for (int i = 0; i < 10000; ++i) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;  // LCG for varied inputs
    const uint32_t k0 = uint32_t(x >> 32), k1 = uint32_t(x), c0 = uint32_t(x >> 17);
    const uint32_t c1 = uint32_t(x >> 7), c2 = uint32_t(i), c3 = uint32_t(x >> 40);
    philox4x32_ctr_t c = {{c0, c1, c2, c3}};
    philox4x32_key_t k = {{k0, k1}};
    const philox4x32_ctr_t r = philox4x32_R(10, c, k);
    const entrain::detail::Words w = entrain::detail::philox_words(k0, k1, c0, c1, c2, c3);
    ASSERT_EQ(w.v0, r.v[0]);
    ASSERT_EQ(w.v1, r.v[1]);
    ASSERT_EQ(w.v2, r.v[2]);
    ASSERT_EQ(w.v3, r.v[3]);
  }
}

TEST(Philox, KnownAnswer) {
  // Random123's published known-answer vector for philox4x32_R(10): ctr = key = 0.
  philox4x32_ctr_t c = {{0, 0, 0, 0}};
  philox4x32_key_t k = {{0, 0}};
  const philox4x32_ctr_t r = philox4x32_R(10, c, k);
  EXPECT_EQ(r.v[0], 0x6627e8d5u);
  EXPECT_EQ(r.v[1], 0xe169c58du);
  EXPECT_EQ(r.v[2], 0xbc57ac4cu);
  EXPECT_EQ(r.v[3], 0x9b00dbd8u);
  const entrain::detail::Words w = entrain::detail::philox_words(0, 0, 0, 0, 0, 0);
  EXPECT_EQ(w.v0, 0x6627e8d5u);
}

// Every form of the batch Philox this CPU runs equals philox_words, over tails of every length.
TEST(Philox, BlockFormsEqualPlainWords) {
  std::vector<entrain::detail::PhiloxBlockFn> forms = {entrain::detail::philox_block_generic,
                                                       entrain::detail::philox_block_for_cpu()};
#ifdef ENTRAIN_PHILOX_X86
  if (__builtin_cpu_supports("avx512f")) forms.push_back(entrain::detail::philox_block_avx512);
  if (__builtin_cpu_supports("avx2")) forms.push_back(entrain::detail::philox_block_avx2);
#endif
  const size_t n = 203;
  std::vector<uint64_t> id(n), w0(n), w1(n), w2(n), w3(n);
  uint64_t x = 99;
  for (size_t j = 0; j < n; ++j) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    id[j] = x;
  }
  for (auto f : forms) {
    for (size_t len : {size_t(0), size_t(1), size_t(7), size_t(8), size_t(9), n}) {
      std::fill(w0.begin(), w0.end(), ~0ull);
      f(0x9abcdef0u, 17u, 5u, 3u, len, id.data(), w0.data(), w1.data(), w2.data(), w3.data());
      for (size_t j = 0; j < n; ++j) {
        if (j >= len) {
          ASSERT_EQ(w0[j], ~0ull) << "wrote past n";
          continue;
        }
        const entrain::detail::Words r = entrain::detail::philox_words(
            0x9abcdef0u, 17u, uint32_t(id[j]), uint32_t(id[j] >> 32), 5u, 3u);
        ASSERT_EQ(w0[j], r.v0) << j;
        ASSERT_EQ(w1[j], r.v1) << j;
        ASSERT_EQ(w2[j], r.v2) << j;
        ASSERT_EQ(w3[j], r.v3) << j;
      }
    }
  }
}

// The sampler's word forms give the bits of the double forms they replace.
TEST(FastMath, WordFormsEqualDoubleForms) {
  auto bits = [](double d) {
    uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    return b;
  };
  for (uint64_t i = 0; i < 300000; ++i) {
    // Both ends of the range, the quadrant edges and a spread in between.
    const uint64_t x = i < 100 ? i : (i < 200 ? 0xffffffffull - (i - 100)
                                     : (i < 1000 ? (uint64_t(i % 4) << 30) + (i % 7) - 3
                                                 : (i * 2654435761ull) & 0xffffffffull));
    const uint64_t w = x & 0xffffffffull;
    const double u = (double(uint32_t(w)) + 0.5) * 0x1p-32;
    ASSERT_EQ(bits(fm::uniform32(w)), bits(u)) << w;
    double s1, c1, s2, c2;
    fm::sincos_2pi_word(w, s1, c1);
    fm::sincos_2pi(u, s2, c2);
    ASSERT_EQ(bits(s1), bits(s2)) << w;
    ASSERT_EQ(bits(c1), bits(c2)) << w;
  }
}

TEST(FastMath, LogOnUniformRange) {
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double u = (double(uint32_t(i) * 2654435761u) + 0.5) * 0x1p-32;
    const double ref = std::log(u);
    worst = std::fmax(worst, std::fabs(fm::log(u) - ref) / std::fmax(std::fabs(ref), 1e-300));
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(fm::log(1.0), 0.0);
}

TEST(FastMath, ExpOnSamplerRange) {
  double worst = 0;
  for (int i = -40000; i <= 40000; ++i) {
    const double x = i * 1e-3;  // sigma * z spans a few tens at most
    worst = std::fmax(worst, std::fabs(fm::exp(x) / std::exp(x) - 1.0));
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_TRUE(std::isfinite(fm::exp(1e6)));  // clamped, never inf
  EXPECT_GT(fm::exp(-1e6), 0.0);
}

TEST(FastMath, SinCosHalfPi) {
  double worst = 0;
  for (int i = -100000; i <= 100000; ++i) {
    const double x = i * (1.5707963267948966 / 100000);
    double s, c;
    fm::sincos_half_pi(x, s, c);
    worst = std::fmax(worst, std::fabs(s - std::sin(x)));
    worst = std::fmax(worst, std::fabs(c - std::cos(x)));
    if (x != 0.0) {
      EXPECT_NEAR(s / std::sin(x), 1.0, 1e-15) << x;  // relative, small angles too
    }
  }
  EXPECT_LT(worst, 1e-15);
  double s, c;
  fm::sincos_half_pi(1e-9, s, c);
  EXPECT_DOUBLE_EQ(s, std::sin(1e-9));
  fm::sincos_half_pi(1.5707963267948966, s, c);
  EXPECT_EQ(s, 1.0);
  EXPECT_LT(std::fabs(c), 1e-16);
}

TEST(FastMath, BoxMullerAngle) {
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double u = (i + 0.5) / 200000.0;
    double s, c;
    fm::sincos_2pi(u, s, c);
    worst = std::fmax(worst, std::fabs(s - std::sin(2 * M_PI * u)));
    worst = std::fmax(worst, std::fabs(c - std::cos(2 * M_PI * u)));
  }
  EXPECT_LT(worst, 2e-15);
}

}  // namespace
