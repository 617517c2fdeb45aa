#include "dem/experiment/wind_progress.hpp"

#include <algorithm>
#include <utility>

namespace entrain::dem::experiment {

WindProgress::WindProgress(ProgressFn progress, double u_star_m_s, double duration_s)
    : progress_(std::move(progress)), stage_("wind u*=" + std::to_string(u_star_m_s)),
      duration_(duration_s), report_every_(duration_s / 200.0), next_report_(report_every_) {}

bool WindProgress::after_step(Engine&, const WindStep& step) {
  const double elapsed = step.time_s;
  if (elapsed >= next_report_ || elapsed >= duration_ - 1e-9 * step.dt_s) {
    progress_({stage_, std::min(elapsed, duration_), duration_});
    next_report_ += report_every_;
  }
  return false;
}

}  // namespace entrain::dem::experiment
