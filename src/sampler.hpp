// Batched counter-based sampling kernels. Not installed.
#pragma once

#include <cstddef>
#include <cstdint>

#include "entrain/entrain.h"
#include "src/domain.hpp"
#include "src/physics.hpp"

namespace entrain::detail {

// Everything a launch kernel needs, resolved from scheme, material and options.
struct LaunchSetup {
  int model;       // entrain_launch_model
  int transform;   // entrain_transform
  bool check;
  uint32_t seed, purpose, step;
  double gravity_m_s2;
  entrain_material_params p;
  // Version 2 shapes in use (docs/scheme-format.md, "Sampling draws"): a Weibull speed (scheme
  // launch law only) and a Weibull alpha. Both false: the lognormal draws of version 1.
  bool speed_weibull = false, alpha_weibull = false;
  // The call's domain policy (resolved: extrapolate, clamp or refuse) and the material's domain.
  // Extrapolate checks nothing; the classic launch models are no fit of the scheme and are
  // never placed in its domain.
  int domain_policy = ENTRAIN_DOMAIN_EXTRAPOLATE;
  const Domain* domain = nullptr;
};

struct CountSetup {
  bool check;
  uint32_t seed, purpose, step;
  double dt_s;
  double inv_weight;
  bool own_threshold;      // threshold from Eq. 12 (default cohesion) instead of the u*t view
  entrain_constants c;
  entrain_material_params p;
  const RateTable* rate_table = nullptr;  // the material's, for rate form 3
  const ThresholdTable* threshold_table = nullptr;  // the material's, for threshold form 4
  int domain_policy = ENTRAIN_DOMAIN_EXTRAPOLATE;  // resolved, as LaunchSetup's
  const Domain* domain = nullptr;
};

// Element views and ids of one call.
struct Walk {
  size_t n0, n1;
  uint64_t id_base;
  int64_t id_s0, id_s1;
};

// Both return the bad elements, those refused by the domain policy included (NaN), and tally
// the elements outside the domain (clamped or refused) in *domain.
size_t sample_launch(const LaunchSetup& s, const Walk& w, entrain_view u_star, entrain_view d,
                     entrain_out u, entrain_out v, entrain_out wv, DomainTally& domain);
size_t sample_counts(const CountSetup& s, const Walk& w, entrain_view u_star, entrain_view d,
                     entrain_view u_star_t, entrain_view area, entrain_out counts,
                     entrain_out expected, DomainTally& domain);

// One Poisson variate from two 53-bit uniforms (exposed for tests).
double poisson_from_uniforms(double lambda, double u1, double u2);

}  // namespace entrain::detail
