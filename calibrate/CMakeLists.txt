# calibrate/: campaigns -> DEM cases -> fits -> scheme + report. One library per part
# (fit, core, study) and the two commands, entrain-calibrate and entrain-study.
find_package(GSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# fit/: the fitting code alone (GSL), so that its tests need neither DEM nor campaigns.
entrain_part_library(entrain_calibrate_fit calibrate/fit
  SOURCES fit/domain.cpp fit/form_select.cpp fit/launch_fit.cpp fit/published_thresholds.cpp fit/rate_threshold.cpp fit/scheme_fit.cpp fit/stats.cpp
  DEPENDS GSL::gsl entrain_common)
add_library(entrain::calibrate_fit ALIAS entrain_calibrate_fit)

# core/: campaigns, result store, execution (threads, shards, MPI), scheme writer, report,
# command line. Runner-agnostic: the DEM runner is linked into the executable only, so the
# tests drive the same code with a synthetic runner.
set(ENTRAIN_CALIBRATE_CORE_IO_SOURCES
  core/campaign.cpp
  core/cli.cpp
  core/estimate.cpp
  core/report.cpp
  core/report_launch.cpp
  core/report_scheme.cpp
  core/results.cpp
  core/scheme_domain.cpp
  core/scheme_writer.cpp
  core/store.cpp
  core/threshold_definitions.cpp)
entrain_part_library(entrain_calibrate_core calibrate/core
  SOURCES ${ENTRAIN_CALIBRATE_CORE_IO_SOURCES} core/execute.cpp
  DEPENDS entrain_calibrate_fit entrain_common nlohmann_json::nlohmann_json CLI11::CLI11
          Threads::Threads
  PRIVATE_DEPENDS entrain::entrain)
add_library(entrain::calibrate_core ALIAS entrain_calibrate_core)
target_compile_definitions(entrain_calibrate_core PRIVATE
  ENTRAIN_CALIBRATE_VERSION="${PROJECT_VERSION}")
entrain_sanitize_io_sources_at_O0(${ENTRAIN_CALIBRATE_CORE_IO_SOURCES})
if(ENTRAIN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(entrain_calibrate_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(entrain_calibrate_core PUBLIC ENTRAIN_HAVE_MPI=1)
endif()

# app/: the DEM runner (the one place calibrate meets dem/) and the command. The study's command
# runs the same runner.
entrain_part_library(entrain_calibrate_app calibrate/app
  SOURCES app/dem_runner.cpp
  DEPENDS entrain_calibrate_core
  PRIVATE_DEPENDS entrain_dem_experiment entrain_dem_bed entrain_dem_core)
add_executable(entrain-calibrate app/main.cpp)
target_link_libraries(entrain-calibrate PRIVATE entrain_calibrate_app entrain_warnings)
entrain_install_tools(entrain-calibrate)
if(ENTRAIN_INSTALL)
  # The shipped campaigns (Table 2, quick, the studies'), for `entrain-calibrate run <file>`.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/campaigns/ DESTINATION ${CMAKE_INSTALL_DATADIR}/entrain/campaigns
          COMPONENT tools FILES_MATCHING PATTERN "*.json")
endif()

# study/: the accuracy-cost study (docs/accuracy.md), its library and its command.
add_subdirectory(study)
