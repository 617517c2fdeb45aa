// entrain-study: the accuracy-cost study on the real DEM runner (docs/accuracy.md).
#include <iostream>

#include "calibrate/app/dem_runner.hpp"
#include "calibrate/study/study_cli.hpp"

int main(int argc, char** argv) {
  return entrain::cal::study::study_main(argc, argv, entrain::cal::make_dem_runner, std::cout, std::cerr);
}
