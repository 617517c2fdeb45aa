// Progress of a wind run: about 200 reports over its duration, and one at its end.
#pragma once

#include <string>

#include "dem/experiment/case_spec.hpp"
#include "dem/experiment/wind_observer.hpp"

namespace entrain::dem::experiment {

class WindProgress final : public WindObserver {
 public:
  WindProgress(ProgressFn progress, double u_star_m_s, double duration_s);
  bool after_step(Engine& engine, const WindStep& step) override;

 private:
  ProgressFn progress_;
  std::string stage_;
  double duration_, report_every_, next_report_;
};

}  // namespace entrain::dem::experiment
