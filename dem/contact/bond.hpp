// Breakable bond (seed Eq. 4-5, bonded branch; Comola et al. 2019): a bonded pair keeps the
// linear normal spring-dashpot in tension (overlap < 0) and the tangential spring without the
// Coulomb cap. It breaks for good, in the step where it happens, when the spring tension
// -k_n delta_n or the tangential spring force |k_s h| exceeds F_Phi; from that step on the pair
// is an ordinary unbonded contact (or no contact if the grains are apart).
#pragma once

#include <cstdint>

#include "dem/contact/coefficients.hpp"
#include "dem/contact/lane.hpp"

namespace entrain::dem::contact {

enum class BondCheck : std::uint8_t { intact, tension, shear };

/// Which limit, if any, the bonded pair exceeds. tension_N = -k_n delta (> 0 in tension),
/// shear2_N2 = |k_s h|^2; force_N is set to the force that exceeded F_Phi.
ENTRAIN_CONTACT_FN BondCheck check_bond(double tension_N, double shear2_N2, double F_phi_N,
                                        double& force_N) {
  if (tension_N > F_phi_N) {
    force_N = tension_N;
    return BondCheck::tension;
  }
  if (shear2_N2 > F_phi_N * F_phi_N) {
    force_N = __builtin_sqrt(shear2_N2);
    return BondCheck::shear;
  }
  return BondCheck::intact;
}

/// The same for a contact of coefficients c, overlap delta and updated history h.
ENTRAIN_CONTACT_FN BondCheck check_bond(const Coefficients& c, double delta, double hx, double hy,
                                        double hz, double F_phi_N, double& force_N) {
  return check_bond(-c.kn * delta, c.ks * c.ks * (hx * hx + hy * hy + hz * hz), F_phi_N, force_N);
}

}  // namespace entrain::dem::contact
