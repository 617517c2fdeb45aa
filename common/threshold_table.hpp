// The threshold table, the threshold form that holds a campaign's mean threshold at each of its
// (d, F_phi) nodes (docs/scheme-format.md, "threshold (version 2)"), for a DEM whose thresholds
// no product of a diameter law and a cohesion law follows (docs/calibration.md, "Table 2 on the
// near-bed flow"): one stateless kernel that the runtime serves and the calibration fits with.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "common/table_bracket.hpp"
#include "common/threshold_law.hpp"

namespace entrain::common {

// One node: a diameter d, a bond strength F = F_phi / G in grain weights and the threshold u*t
// measured there, at the material's own constants.
struct ThresholdNode {
  double d_m, F_phi_over_weight, u_star_t_m_s;
};

// The nodes by diameter, then by F, each as ln A = ln(u*t / sqrt(B)), B = ((rho_p - rho_f)/rho_f)
// g d (Eq. 12's cohesionless scale, so that A is the node's own A_N), against ln(1 + F).
struct ThresholdTable {
  struct Level {
    double ln_one_plus_F, ln_A;
  };
  struct Diameter {
    double ln_d;
    std::vector<Level> levels;  // ln_one_plus_F strictly increasing, ln_A not decreasing
  };
  std::vector<Diameter> diameters;  // ln_d strictly increasing
};

// Why nodes make no table: two at the same (d, F), or, at one diameter, a threshold below the
// one at a weaker bond (a bond never makes a bed easier to lift; the calibrated domain's
// threshold band, src/domain.hpp, relies on it). `node` is the index in the nodes of the later
// (duplicate) or the weaker-held (falling) one, `other` that of its partner.
struct ThresholdTableCheck {
  enum class Problem { none, duplicate, falling } problem = Problem::none;
  std::size_t node = 0, other = 0;
};

// The table of `nodes` (in any order) of a material of density rho_p in air rho_f under g; empty
// with *check (if given) saying why when the nodes make none.
inline ThresholdTable threshold_table(const std::vector<ThresholdNode>& nodes, double density_kg_m3,
                                      double rho_f_kg_m3, double g_m_s2, ThresholdTableCheck* check = nullptr) {
  std::vector<std::size_t> order(nodes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const ThresholdNode &x = nodes[a], &y = nodes[b];
    return x.d_m < y.d_m || (x.d_m == y.d_m && x.F_phi_over_weight < y.F_phi_over_weight);
  });
  auto refuse = [&](ThresholdTableCheck::Problem p, std::size_t node, std::size_t other) {
    if (check) *check = {p, node, other};
    return ThresholdTable{};
  };
  ThresholdTable t;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const ThresholdNode& n = nodes[order[k]];
    const bool same_d = k > 0 && n.d_m == nodes[order[k - 1]].d_m;
    if (same_d) {
      const ThresholdNode& prev = nodes[order[k - 1]];
      if (n.F_phi_over_weight == prev.F_phi_over_weight)
        return refuse(ThresholdTableCheck::Problem::duplicate, std::max(order[k], order[k - 1]),
                      std::min(order[k], order[k - 1]));
      if (n.u_star_t_m_s < prev.u_star_t_m_s)
        return refuse(ThresholdTableCheck::Problem::falling, order[k], order[k - 1]);
    }
    if (!same_d) t.diameters.push_back({std::log(n.d_m), {}});
    const double B = threshold_buoyant_m2_s2(density_kg_m3, rho_f_kg_m3, g_m_s2, n.d_m);
    t.diameters.back().levels.push_back({std::log1p(n.F_phi_over_weight), std::log(n.u_star_t_m_s) - 0.5 * std::log(B)});
  }
  if (check) *check = {};
  return t;
}

// u*t = A sqrt(((rho_p - rho_f)/rho_f) g d) at (d, F), NaN for an empty table. ln A is linear in
// ln(1 + F) along each diameter's nodes, then linear in ln d between the two diameters that
// bracket d; beyond the nodes the end pair extrapolates, and a single node (a single diameter)
// is constant in F (in d). Beyond the first or last diameter the two end diameters' lines in F,
// continued apart, need not keep the threshold rising with the bond: there ln A is the largest it
// is at any weaker bond (a stronger bond never holds a grain less), which inside changes nothing.
// At a node with the material's own constants it is the node's u*t; a host's own constants (air
// density, g) enter through B, as in every Eq. 12 form.
inline double threshold_table_m_s(const ThresholdTable& t, double d_m, double F_phi_over_weight,
                                  double density_kg_m3, double rho_f_kg_m3, double g_m_s2) {
  if (t.diameters.empty()) return std::numeric_limits<double>::quiet_NaN();
  auto along = [](const ThresholdTable::Diameter& dd, double x) {
    std::size_t i0, i1;
    double f;
    table_bracket(dd.levels.size(), [&](std::size_t i) { return dd.levels[i].ln_one_plus_F; }, x, i0, i1, f);
    return dd.levels[i0].ln_A + f * (dd.levels[i1].ln_A - dd.levels[i0].ln_A);
  };
  std::size_t j0, j1;
  double f;
  table_bracket(t.diameters.size(), [&](std::size_t j) { return t.diameters[j].ln_d; }, std::log(d_m), j0, j1, f);
  const ThresholdTable::Diameter &lo = t.diameters[j0], &hi = t.diameters[j1];
  auto ln_A_at = [&](double x) {
    const double a0 = along(lo, x), a1 = along(hi, x);
    return a0 + f * (a1 - a0);
  };
  const double x = std::log1p(F_phi_over_weight);
  double ln_A = ln_A_at(x);
  if (f < 0.0 || f > 1.0) {
    // The lines are piecewise linear in x with their corners at the nodes' bonds: the largest
    // value below x is at a corner or at F = 0.
    if (x > 0.0) ln_A = std::max(ln_A, ln_A_at(0.0));
    for (const ThresholdTable::Diameter* dd : {&lo, &hi})
      for (const ThresholdTable::Level& l : dd->levels)
        if (l.ln_one_plus_F < x) ln_A = std::max(ln_A, ln_A_at(l.ln_one_plus_F));
  }
  const double B = threshold_buoyant_m2_s2(density_kg_m3, rho_f_kg_m3, g_m_s2, d_m);
  return std::exp(ln_A) * std::sqrt(B);
}

}  // namespace entrain::common
