#include "dem/experiment/threshold_guess.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"

namespace entrain::dem::experiment {

namespace {

// The known thresholds a guess may rest on: finite, positive, at another bond strength.
std::vector<KnownThreshold> usable(const std::vector<KnownThreshold>& known, double bond_G) {
  std::vector<KnownThreshold> k;
  for (const KnownThreshold& t : known)
    if (std::isfinite(t.u_star_t_m_s) && t.u_star_t_m_s > 0.0 && std::isfinite(t.bond_strength_G) &&
        t.bond_strength_G >= 0.0 && t.bond_strength_G != bond_G)
      k.push_back(t);
  return k;
}

}  // namespace

double shao_lu_threshold_m_s(const CaseSpec& s) {
  const double g = common::kGravity_m_s2;
  const double rf = s.air.density_kg_m3, d = s.diameter_m;
  const double gamma = s.bond_strength_G * grain_mass_kg(s) * g / d;  // gamma = F_Phi / d
  return 0.111 * std::sqrt((s.material.density_kg_m3 - rf) / rf * g * d + gamma / (rf * d));
}

double threshold_guess_m_s(const CaseSpec& s, const std::vector<KnownThreshold>& known,
                           int* points_used) {
  std::vector<KnownThreshold> k = usable(known, s.bond_strength_G);
  const double c = s.bond_strength_G;
  auto sl2 = [&](double g) {
    CaseSpec t = s;
    t.bond_strength_G = g;
    const double u = shao_lu_threshold_m_s(t);
    return u * u;
  };
  if (points_used) *points_used = 0;
  if (k.empty()) return shao_lu_threshold_m_s(s);
  // Nearest two bond strengths in F_Phi (ties: the weaker bond first, so the order of `known`
  // does not matter).
  std::sort(k.begin(), k.end(), [c](const KnownThreshold& a, const KnownThreshold& b) {
    const double da = std::fabs(a.bond_strength_G - c), db = std::fabs(b.bond_strength_G - c);
    return da != db ? da < db : a.bond_strength_G < b.bond_strength_G;
  });
  const KnownThreshold& a = k[0];
  const KnownThreshold* b = nullptr;
  for (const KnownThreshold& t : k)
    if (t.bond_strength_G != a.bond_strength_G) {
      b = &t;
      break;
    }
  if (points_used) *points_used = b ? 2 : 1;
  const double a2 = a.u_star_t_m_s * a.u_star_t_m_s;
  const double u2 =
      b ? a2 + (b->u_star_t_m_s * b->u_star_t_m_s - a2) / (b->bond_strength_G - a.bond_strength_G) *
                   (c - a.bond_strength_G)
        : a2 + sl2(c) - sl2(a.bond_strength_G);
  double floor_u = 0.0;
  for (const KnownThreshold& t : k)
    if (t.bond_strength_G < c) floor_u = std::max(floor_u, t.u_star_t_m_s);
  const double u = std::max(u2 > 0.0 ? std::sqrt(u2) : 0.0, floor_u);
  return u > 0.0 ? u : shao_lu_threshold_m_s(s);  // a line falling through zero, nothing weaker
}

}  // namespace entrain::dem::experiment
