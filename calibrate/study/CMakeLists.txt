# study/: the accuracy-cost study (docs/accuracy.md), its library and the entrain-study command.
# Its tests are in tests/calibrate/study/.
set(ENTRAIN_CALIBRATE_STUDY_SOURCES
  study.cpp
  study_cli.cpp
  study_report.cpp
  study_run.cpp)
add_library(entrain_calibrate_study STATIC ${ENTRAIN_CALIBRATE_STUDY_SOURCES})
add_library(entrain::calibrate_study ALIAS entrain_calibrate_study)
target_include_directories(entrain_calibrate_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_calibrate_study
  PUBLIC entrain_calibrate_core entrain_calibrate_fit
  PRIVATE entrain::common entrain_warnings)
# All of the study's sources read or write JSON and command lines.
entrain_sanitize_io_sources_at_O0(${ENTRAIN_CALIBRATE_STUDY_SOURCES})

# The command runs the calibration's own DEM runner (calibrate/app/dem_runner.cpp).
add_executable(entrain-study
  study_main.cpp
  ${PROJECT_SOURCE_DIR}/calibrate/app/dem_runner.cpp)
target_link_libraries(entrain-study PRIVATE entrain_calibrate_study entrain_dem entrain_warnings)
