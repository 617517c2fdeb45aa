// The real runner: one campaign case through the DEM experiment layer
// (dem/experiment/entrainment_case.hpp): cached bed, threshold search, rate at each u*.
#pragma once

#include <memory>
#include <string>

#include "calibrate/core/execute.hpp"

namespace entrain::cal {

// Beds are cached under <store_dir>/bed-cache (shared by the cohesion levels of one bed).
std::unique_ptr<CaseRunner> make_dem_runner(const Campaign& campaign, const std::string& store_dir);

}  // namespace entrain::cal
