// The C++ RAII wrapper (include/entrain/entrain.hpp): ownership, exceptions, same numbers as C.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "entrain/entrain.hpp"

namespace {

TEST(CppApi, LoadsAndComputesLikeTheCApi) {
  entrain::Scheme s = entrain::Scheme::load_default();
  EXPECT_EQ(s.name(), "jia-wang-table3");
  const int sand = s.material("sand");
  const double ut = s.threshold(sand, 2e-4);
  EXPECT_NEAR(ut, 0.22851015478529613, 1e-15);
  EXPECT_DOUBLE_EQ(s.rate(sand, 2e-4, 0.5, ut) * 0.01 * 1e-3,
                   s.expected_count(sand, 2e-4, 0.5, ut, 0.01, 1e-3));
  entrain::Scheme moved = std::move(s);
  EXPECT_EQ(moved.material_count(), 2);
  EXPECT_EQ(moved.material_name(1), "snow");
}

TEST(CppApi, ErrorsBecomeExceptionsWithTheCError) {
  try {
    entrain::Scheme::load_buffer("{\"format\": \"entrain-scheme\", \"version\": 3}");
    FAIL() << "no exception";
  } catch (const entrain::Error& e) {
    EXPECT_EQ(e.code(), ENTRAIN_ERR_UNKNOWN_VERSION);
    EXPECT_STREQ(e.json_pointer(), "/version");
    EXPECT_NE(std::string(e.what()).find("ENTRAIN_ERR_UNKNOWN_VERSION"), std::string::npos);
  }
  entrain::Scheme s = entrain::Scheme::load_default();
  EXPECT_THROW(s.material("dust"), entrain::Error);
  EXPECT_THROW(s.threshold(0, -1.0), entrain::Error);
  EXPECT_THROW(entrain::Scheme::load_file("/nonexistent.json"), entrain::Error);
}

TEST(CppApi, BatchedSamplingReportsBadElementsWithoutThrowing) {
  entrain::Scheme s = entrain::Scheme::load_default();
  std::vector<double> us = {0.5, NAN, 0.7}, u(3), v(3), w(3);
  const double d = 2e-4;
  entrain::Options o;
  o.fast();
  auto r = s.sample_launch(1, &o, 1, 1, entrain::batch(3), entrain::view(us.data()),
                           entrain::scalar(&d), entrain::out(u.data()), entrain::out(v.data()),
                           entrain::out(w.data()));
  EXPECT_EQ(r.n_bad, 1u);
  EXPECT_TRUE(std::isnan(u[1]));
  EXPECT_GT(u[0], 0.0);
  EXPECT_FALSE(entrain::version().empty());
}

}  // namespace
