#include "calibrate/fit/launch_fit.hpp"

#include <cmath>

namespace entrain::cal::fit {

LaunchFits fit_launch_record(const std::vector<LaunchSample>& samples) {
  LaunchFits f;
  f.n = samples.size();
  std::vector<double> sp, al, be;
  for (const LaunchSample& s : samples) {
    if (std::isfinite(s.speed_m_s) && s.speed_m_s > 0.0) sp.push_back(s.speed_m_s);
    if (std::isfinite(s.alpha_deg) && s.alpha_deg > 0.0)
      al.push_back(s.alpha_deg);
    else
      ++f.alpha_left_out;
    if (std::isfinite(s.beta_deg)) be.push_back(s.beta_deg);
  }
  if (sp.size() >= 2) {
    f.speed = fit_lognormal(sp);
    f.speed_ok = true;
  }
  if (al.size() >= 2) {
    f.alpha = fit_lognormal(al);
    f.alpha_ok = true;
  }
  if (be.size() >= 2) {
    f.beta = fit_normal(be);
    f.beta_ok = true;
  }
  return f;
}

}  // namespace entrain::cal::fit
