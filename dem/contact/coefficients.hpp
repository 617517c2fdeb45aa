// The coefficients of the contact law (seed Eq. 4-5, docs/physics.md), computed in one place:
//  - from the material, once per force pass: 2 beta_n, k_s / k_n = 1 / kappa*,
//    2 beta_s sqrt(k_s / k_n) and mu (LawConstants);
//  - from the two partners, once per listed pair (or per wall contact): k_n and sqrt(m_eff k_n)
//    (ContactStiffness), with a wall a partner of infinite mass and stiffness (m_eff = m,
//    k_n = pi d E / 4 of the grain);
//  - per contact, from those two: k_n, c_n = 2 beta_n sqrt(m_eff k_n), k_s = k_n / kappa* and
//    c_s = 2 beta_s sqrt(m_eff k_s) (Coefficients).
#pragma once

#include "dem/contact/lane.hpp"
#include "dem/contact/normal.hpp"

namespace entrain::dem::contact {

/// What the law takes from the material.
struct LawConstants {
  double two_bn = 0.0;       ///< 2 beta_n
  double inv_kstar = 0.0;    ///< k_s / k_n = 1 / kappa*
  double two_bs_sqrt = 0.0;  ///< 2 beta_s sqrt(k_s / k_n): c_s = two_bs_sqrt sqrt(m_eff k_n)
  double mu = 0.0;           ///< Coulomb friction coefficient
};

ENTRAIN_CONTACT_FN LawConstants law_constants(double damping_normal, double stiffness_ratio,
                                              double damping_tangential, double friction) {
  LawConstants c;
  c.two_bn = 2.0 * damping_normal;
  c.inv_kstar = 1.0 / stiffness_ratio;
  c.two_bs_sqrt = 2.0 * damping_tangential * __builtin_sqrt(c.inv_kstar);
  c.mu = friction;
  return c;
}

/// What a contact stores of its two partners: k_n and sqrt(m_eff k_n).
struct ContactStiffness {
  double kn = 0.0;  ///< N/m
  double sq = 0.0;  ///< kg/s
};

/// Two grains: harmonic-mean k_n and the reduced mass.
ENTRAIN_CONTACT_FN ContactStiffness pair_stiffness(double ra_m, double rb_m, double ma_kg,
                                                   double mb_kg, double E_Pa) {
  ContactStiffness s;
  s.kn = pair_normal_stiffness(ra_m, rb_m, E_Pa);
  s.sq = __builtin_sqrt(effective_mass(ma_kg, mb_kg) * s.kn);
  return s;
}

/// A grain and a wall: the grain's own k_n, m_eff = m.
ENTRAIN_CONTACT_FN ContactStiffness wall_stiffness(double r_m, double m_kg, double E_Pa) {
  ContactStiffness s;
  s.kn = wall_normal_stiffness(r_m, E_Pa);
  s.sq = __builtin_sqrt(m_kg * s.kn);
  return s;
}

/// The four coefficients of one contact.
struct Coefficients {
  double kn, cn, ks, cs;
};

ENTRAIN_CONTACT_FN Coefficients coefficients(const LawConstants& law, double kn, double sq) {
  return {kn, law.two_bn * sq, kn * law.inv_kstar, law.two_bs_sqrt * sq};
}

}  // namespace entrain::dem::contact
