// A seeded GSL generator (Mersenne Twister) owned by a unique_ptr, for the fit tests' draws.
#pragma once

#include <memory>

#include <gsl/gsl_rng.h>

namespace entrain::cal::testing {

using RngPtr = std::unique_ptr<gsl_rng, void (*)(gsl_rng*)>;

inline RngPtr make_rng(unsigned long seed) {
  RngPtr r(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(r.get(), seed);
  return r;
}

}  // namespace entrain::cal::testing
