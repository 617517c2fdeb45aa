// The power table, the rate form that holds what a campaign measured at each of its nodes
// (docs/scheme-format.md, "rate (version 2)"): one stateless kernel that the runtime serves and
// the calibration fits with.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "common/table_bracket.hpp"

namespace entrain::common {

// One node: a diameter d, its dimensionless threshold T = u*t / sqrt(g d) (one per cohesion
// level), the rate at that threshold N_t and the power b of u*/u*t above it.
struct RateNode {
  double d_m, threshold_over_sqrt_gd, rate_at_threshold_per_m2_s, exponent;
};

// The nodes by diameter, then by T, with lambda = ln(N_t d^2 sqrt(d/g)), the rate in grains per
// d^2 per sqrt(d/g).
struct RateTable {
  struct Level {
    double ln_T, lambda, exponent;
  };
  struct Diameter {
    double ln_d;
    std::vector<Level> levels;  // ln_T strictly increasing
  };
  std::vector<Diameter> diameters;  // ln_d strictly increasing
};

// The table of `nodes` (in any order) for gravity g. Two nodes at the same (d, T) make no table:
// it is returned empty and *duplicate (if given) is the index in `nodes` of the later one.
inline RateTable rate_table(const std::vector<RateNode>& nodes, double g, std::size_t* duplicate = nullptr) {
  std::vector<std::size_t> order(nodes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const RateNode &x = nodes[a], &y = nodes[b];
    return x.d_m < y.d_m || (x.d_m == y.d_m && x.threshold_over_sqrt_gd < y.threshold_over_sqrt_gd);
  });
  RateTable t;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const RateNode& n = nodes[order[k]];
    if (k > 0) {
      const RateNode& prev = nodes[order[k - 1]];
      if (n.d_m == prev.d_m && n.threshold_over_sqrt_gd == prev.threshold_over_sqrt_gd) {
        if (duplicate) *duplicate = std::max(order[k], order[k - 1]);
        return {};
      }
    }
    if (t.diameters.empty() || n.d_m != nodes[order[k - 1]].d_m) t.diameters.push_back({std::log(n.d_m), {}});
    const double lambda =
        std::log(n.rate_at_threshold_per_m2_s) + 2.0 * std::log(n.d_m) + 0.5 * std::log(n.d_m / g);
    t.diameters.back().levels.push_back({std::log(n.threshold_over_sqrt_gd), lambda, n.exponent});
  }
  return t;
}

// N_e = N_t (u*/u*t)^b above the threshold, 0 at and below it, NaN for u*t <= 0 or an empty
// table. Between nodes lambda and b are linear in ln T along each diameter's nodes, then linear
// in ln d between diameters; beyond the nodes the end pair extrapolates, and a single node is
// constant.
inline double rate_power_table(const RateTable& t, double g, double u_star, double u_star_t, double d) {
  if (!(u_star > u_star_t)) return 0.0;
  if (!(u_star_t > 0.0) || t.diameters.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double ln_T = std::log(u_star_t / std::sqrt(g * d));
  auto along = [ln_T](const RateTable::Diameter& dd, double& lambda, double& b) {
    std::size_t i0, i1;
    double f;
    table_bracket(dd.levels.size(), [&](std::size_t i) { return dd.levels[i].ln_T; }, ln_T, i0, i1, f);
    const RateTable::Level &a = dd.levels[i0], &c = dd.levels[i1];
    lambda = a.lambda + f * (c.lambda - a.lambda);
    b = a.exponent + f * (c.exponent - a.exponent);
  };
  std::size_t j0, j1;
  double f;
  table_bracket(t.diameters.size(), [&](std::size_t j) { return t.diameters[j].ln_d; }, std::log(d), j0, j1, f);
  double l0, b0, l1, b1;
  along(t.diameters[j0], l0, b0);
  along(t.diameters[j1], l1, b1);
  const double lambda = l0 + f * (l1 - l0), b = b0 + f * (b1 - b0);
  return std::exp(lambda) / (d * d * std::sqrt(d / g)) * std::pow(u_star / u_star_t, b);
}

}  // namespace entrain::common
