// The real runner: one campaign case through the DEM experiment layer
// (dem/experiment/entrainment_case.hpp): cached bed, threshold search, rate at each u*.
#pragma once

#include <memory>
#include <string>

#include "calibrate/core/execute.hpp"

namespace entrain::cal {

// Beds are cached in ctx.bed_cache_dir (shared by the cohesion levels of one bed, and by any
// campaign whose beds have the same key).
std::unique_ptr<CaseRunner> make_dem_runner(const Campaign& campaign, const RunnerContext& ctx);

}  // namespace entrain::cal
