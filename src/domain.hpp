// The calibrated domain of a material (docs/scheme-format.md, "domain") and what each domain
// policy makes of a point (docs/runtime.md, "Calibrated domain"): the one place that decides
// whether a point is inside, where clamp moves it, and what refuse reports. Not installed.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "entrain/entrain.h"
#include "src/physics.hpp"

namespace entrain::detail {

// One axis of a domain: the interval [lo, hi] a campaign covered and the levels it measured
// (empty where the file gives none). An axis the file does not state has stated = false.
struct DomainAxis {
  bool stated = false;
  double lo = NAN, hi = NAN;
  std::vector<double> levels;
  bool contains(double x) const { return x >= lo && x <= hi; }
  double clamp(double x) const { return x < lo ? lo : (x > hi ? hi : x); }
};

// A material's domain: the diameters and cohesions (F_phi / G) of its campaign, always stated
// when the domain is known, and the u* / u*t and u* of its rate runs, which a file may leave out.
struct Domain {
  bool known = false;
  DomainAxis diameter_m, F_phi_over_weight, u_star_over_threshold, u_star_m_s;
};

// The field of a point that left the domain, or that the domain does not state.
enum class DomainField { none, unknown_domain, diameter, cohesion, threshold, u_star_over_threshold, u_star };

// What a policy made of one point. field none: evaluated where asked (inside the domain, or not
// checked under extrapolate). Otherwise the first field outside: with refused = false the point
// was moved into the domain (clamp), with refused = true it is not evaluated (refuse, or a
// domain that does not state the field: lo and hi NaN, or no domain at all).
struct Placement {
  DomainField field = DomainField::none;
  double value = 0.0;      // the value found: d (m), F_phi / G, u*t (m/s), u* / u*t or u* (m/s)
  double lo = NAN, hi = NAN;  // the domain's interval for it
  bool refused = false;
  bool outside() const { return field != DomainField::none; }
};

// A point the domain cannot place: no domain, or a field it does not state.
inline Placement unplaceable(DomainField field, double value) { return {field, value, NAN, NAN, true}; }

inline Placement outside_of(DomainField field, double value, const DomainAxis& a) {
  return {field, value, a.lo, a.hi, false};
}

// The first field of a point (d, x) outside the domain: the diameter, else x on its axis.
inline Placement first_outside(const Domain& dom, double d, DomainField field, const DomainAxis& axis, double x) {
  if (!dom.diameter_m.contains(d)) return outside_of(DomainField::diameter, d, dom.diameter_m);
  if (!axis.contains(x)) return outside_of(field, x, axis);
  return {};
}

// Whether a checked point is settled: inside (nothing to do), or outside and refused under
// refuse. False: outside under clamp, which the caller moves into the domain.
inline bool settled(Placement& pl, int policy) {
  if (!pl.outside()) return true;
  pl.refused = policy == ENTRAIN_DOMAIN_REFUSE;
  return pl.refused;
}

// The threshold's point (d, F_phi / G). Under clamp a point outside moves to the nearest point
// of the domain in those coordinates (the cohesion kept as F_phi / G, the domain's unit) and
// gamma is recomputed there; inside, d and gamma are untouched, so the threshold is bit for bit
// that of extrapolate.
inline Placement place_threshold(const entrain_material_params& p, const Domain& dom, double g, int policy,
                                 int kind, double value, double& d, double& gamma) {
  if (policy == ENTRAIN_DOMAIN_EXTRAPOLATE) return {};
  if (!dom.known) return unplaceable(DomainField::unknown_domain, d);
  const double f = cohesion_F_over_G(p, d, g, kind, value);
  Placement pl = first_outside(dom, d, DomainField::cohesion, dom.F_phi_over_weight, f);
  if (settled(pl, policy)) return pl;
  d = dom.diameter_m.clamp(d);
  gamma = cohesion_gamma_N_m(p, d, g, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, dom.F_phi_over_weight.clamp(f));
  return pl;
}

// The thresholds the scheme gives at d over the domain's cohesions: [u*t(d, F min), u*t(d, F max)]
// (every threshold form grows with F_phi; a threshold table's nodes must,
// common/threshold_table.hpp). A batch keeps the last diameter's in a ThresholdBand.
struct ThresholdBand {
  double d = NAN, lo = NAN, hi = NAN;
};
inline void threshold_band(const entrain_material_params& p, const ThresholdTable* table, const Domain& dom,
                           const entrain_constants& c, double d, ThresholdBand& band) {
  if (d == band.d) return;
  const double g = c.gravity_m_s2;
  band.d = d;
  band.lo = threshold_u_star(p, table, c, d, cohesion_gamma_N_m(p, d, g, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, dom.F_phi_over_weight.lo));
  band.hi = threshold_u_star(p, table, c, d, cohesion_gamma_N_m(p, d, g, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, dom.F_phi_over_weight.hi));
}

// The rate's point (d, u*, u*t), in the coordinates the rate laws take: d, the threshold u*t
// (which carries the cohesion: it must lie in the band the scheme's thresholds span at d over the
// domain's cohesions; not checked with own_threshold, a threshold the scheme gave at a point
// already placed) and u* / u*t, whose largest calibrated value bounds it above. At or below the
// threshold the rate is zero by definition, whatever the domain says of u* / u*t; between the
// threshold and the rate runs' smallest u* / u*t a law runs from its threshold value to the
// measured runs, which is not checked either. Under clamp d moves into [d min, d max], u*t into
// the band at that d, and u* keeps its ratio to u*t (capped at the largest); inside, nothing
// changes.
inline Placement place_rate(const entrain_material_params& p, const ThresholdTable* table, const Domain& dom,
                            const entrain_constants& c, int policy, bool own_threshold, ThresholdBand& band, double& d, double& us, double& ut) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (policy == ENTRAIN_DOMAIN_EXTRAPOLATE) return {};
  if (!dom.known) return unplaceable(DomainField::unknown_domain, d);
  const bool above = us > ut;
  const double ratio = ut > 0.0 ? us / ut : kInf;
  if (above && !dom.u_star_over_threshold.stated) return unplaceable(DomainField::u_star_over_threshold, ratio);
  Placement pl;
  const double d2 = dom.diameter_m.clamp(d);
  if (d2 != d) pl = outside_of(DomainField::diameter, d, dom.diameter_m);
  double lo = ut, hi = ut;
  if (!own_threshold) {
    threshold_band(p, table, dom, c, d2, band);
    lo = band.lo;
    hi = band.hi;
    if (!pl.outside() && !(ut >= lo && ut <= hi)) pl = {DomainField::threshold, ut, lo, hi, false};
  }
  const double r_max = dom.u_star_over_threshold.hi;
  if (!pl.outside() && above && !(us <= r_max * ut))
    pl = outside_of(DomainField::u_star_over_threshold, ratio, dom.u_star_over_threshold);
  if (settled(pl, policy)) return pl;
  const double ut2 = ut < lo ? lo : (ut > hi ? hi : ut);
  double us2;
  if (!above)
    us2 = ut > 0.0 ? std::fmin(us * (ut2 / ut), ut2) : us;  // stays at or below the threshold
  else if (ut2 == ut)
    us2 = us <= r_max * ut ? us : r_max * ut;
  else
    us2 = (ratio < r_max ? ratio : r_max) * ut2;
  d = d2;
  us = us2;
  ut = ut2;
  return pl;
}

// A launch's point (d, u*): the launch laws were fitted over the rate runs' u* (their speed line
// is in u*) at the campaign's diameters. Under clamp both move into the domain.
inline Placement place_launch(const Domain& dom, int policy, double& d, double& us) {
  if (policy == ENTRAIN_DOMAIN_EXTRAPOLATE) return {};
  if (!dom.known) return unplaceable(DomainField::unknown_domain, d);
  if (!dom.u_star_m_s.stated) return unplaceable(DomainField::u_star, us);
  Placement pl = first_outside(dom, d, DomainField::u_star, dom.u_star_m_s, us);
  if (settled(pl, policy)) return pl;
  d = dom.diameter_m.clamp(d);
  us = dom.u_star_m_s.clamp(us);
  return pl;
}

// The points of one batched call outside the domain: clamped (evaluated at the nearest point)
// and refused (NaN), and the first of them, for the call's message.
struct DomainTally {
  std::size_t clamped = 0, refused = 0;
  Placement first;
  void add(const Placement& pl) {
    if (!pl.outside()) return;
    if (!first.outside()) first = pl;
    (pl.refused ? refused : clamped) += 1;
  }
};

// The public form of a domain (entrain_domain).
entrain_domain public_domain(const Domain& dom);

// What `pl` says of the point, naming the field and the domain of material `name`.
std::string describe(const Placement& pl, const Domain& dom, const std::string& name, int policy);

// The JSON pointer of the domain's field that `pl` names.
std::string domain_pointer(const Placement& pl, const std::string& name);

}  // namespace entrain::detail
