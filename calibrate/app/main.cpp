// entrain-calibrate: DEM campaigns to a fitted entrainment scheme (docs/calibration.md).
#include "calibrate/app/dem_runner.hpp"
#include "calibrate/core/cli.hpp"

int main(int argc, char** argv) {
  return entrain::cal::cli_main(argc, argv, entrain::cal::make_dem_runner, "entrain-calibrate");
}
