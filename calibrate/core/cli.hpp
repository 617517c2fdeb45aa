// The entrain-calibrate command line (run, merge, fit, report, status, presets, campaign).
// The runner is injected: the executable passes the DEM runner, the tests a synthetic one, so
// both drive exactly the same code.
#pragma once

#include "calibrate/core/execute.hpp"

namespace entrain::cal {

// Returns the process exit status (0 success, 1 failure, 2 usage error). Prints progress and
// errors on stderr, results on stdout.
int cli_main(int argc, char** argv, const RunnerFactory& make_runner, const std::string& program_name);

}  // namespace entrain::cal
