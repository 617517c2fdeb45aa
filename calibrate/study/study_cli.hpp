// The entrain-study command line (docs/accuracy.md):
//   entrain-study run    --out DIR [--configs a,b] [--threads N] [scale options]   run or resume
//   entrain-study report --out DIR                                                 tables + plot
//   entrain-study list   [scale options]                                           configurations
// The runner is injected (the executable passes the DEM runner, the tests a synthetic one).
#pragma once

#include <ostream>
#include <string>

#include "calibrate/core/execute.hpp"

namespace entrain::cal::study {

// Returns the exit status: 0 success, 1 failure, 2 usage error (bad argument, message on err).
int study_main(int argc, const char* const* argv, const RunnerFactory& make_runner, std::ostream& out,
               std::ostream& err);

}  // namespace entrain::cal::study
