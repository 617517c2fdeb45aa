#include "calibrate/fit/rate_threshold.hpp"

#include <algorithm>
#include <stdexcept>

namespace entrain::cal::fit {

std::string rate_reading_name(RateReading r) {
  switch (r) {
    case RateReading::interpolated: return "interpolated";
    case RateReading::extrapolated_below: return "extrapolated-below";
    case RateReading::extrapolated_above: return "extrapolated-above";
    case RateReading::none: break;
  }
  return "none";
}

namespace {

// The u* on the power law through (u1, n1) and (u2, n2) at which it equals n_ref.
double power_law_crossing(double u1, double n1, double u2, double n2, double n_ref) {
  const double slope = std::log(n2 / n1) / std::log(u2 / u1);
  return u1 * std::exp(std::log(n_ref / n1) / slope);
}

}  // namespace

RateThreshold rate_defined_threshold(const std::vector<RatePoint>& rates, double n_ref_per_m2_s) {
  if (!(n_ref_per_m2_s > 0.0))
    throw std::invalid_argument("the reference rate must be > 0 per m^2 s, got " + std::to_string(n_ref_per_m2_s));
  std::vector<const RatePoint*> runs;
  for (const RatePoint& p : rates)
    if (p.events > 0 && p.rate_per_m2_s > 0.0 && p.u_star_m_s > 0.0) runs.push_back(&p);
  std::sort(runs.begin(), runs.end(), [](const RatePoint* a, const RatePoint* b) { return a->u_star_m_s < b->u_star_m_s; });
  RateThreshold t;
  t.runs_used = runs.size();
  if (runs.size() < 2) return t;
  std::size_t above = 0;
  while (above < runs.size() && runs[above]->rate_per_m2_s < n_ref_per_m2_s) ++above;
  std::size_t lo, hi;
  if (above == 0) {
    t.reading = RateReading::extrapolated_below;
    lo = 0, hi = 1;
  } else if (above == runs.size()) {
    t.reading = RateReading::extrapolated_above;
    lo = runs.size() - 2, hi = runs.size() - 1;
  } else {
    t.reading = RateReading::interpolated;
    lo = above - 1, hi = above;
  }
  const RatePoint &a = *runs[lo], &b = *runs[hi];
  // Two runs whose rate does not rise with u* fix no power to extrapolate along (near a
  // threshold, single take-offs scatter so); between two runs the bracket itself is the reading
  // when they share a u*.
  if (!(b.u_star_m_s > a.u_star_m_s) || !(b.rate_per_m2_s > a.rate_per_m2_s)) {
    if (t.reading == RateReading::interpolated) t.u_star_m_s = b.u_star_m_s;
    else t.reading = RateReading::none;
    return t;
  }
  t.u_star_m_s = power_law_crossing(a.u_star_m_s, a.rate_per_m2_s, b.u_star_m_s, b.rate_per_m2_s, n_ref_per_m2_s);
  return t;
}

double first_takeoff_equivalent_rate_per_m2_s(double area_m2, double window_s) {
  if (!(area_m2 > 0.0) || !(window_s > 0.0))
    throw std::invalid_argument("the box area and the window must be > 0 (got " + std::to_string(area_m2) + " m^2, " +
                                std::to_string(window_s) + " s)");
  return std::log(2.0) / (area_m2 * window_s);
}

}  // namespace entrain::cal::fit
