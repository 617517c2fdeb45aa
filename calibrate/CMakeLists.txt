# calibrate/: campaigns -> DEM cases -> fits -> scheme + report. One library per part
# (fit, core, study) and the two commands, entrain-calibrate and entrain-study.
find_package(GSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# fit/: the fitting code alone (GSL), so that its tests need neither DEM nor campaigns.
add_library(entrain_calibrate_fit STATIC
  fit/scheme_fit.cpp
  fit/stats.cpp)
add_library(entrain::calibrate_fit ALIAS entrain_calibrate_fit)
target_include_directories(entrain_calibrate_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_calibrate_fit PUBLIC GSL::gsl entrain::common PRIVATE entrain_warnings)

# core/: campaigns, result store, execution (threads, shards, MPI), scheme writer, report,
# command line. Runner-agnostic: the DEM runner is linked into the executable only, so the
# tests drive the same code with a synthetic runner.
set(ENTRAIN_CALIBRATE_CORE_IO_SOURCES
  core/campaign.cpp
  core/cli.cpp
  core/estimate.cpp
  core/report.cpp
  core/results.cpp
  core/scheme_writer.cpp
  core/store.cpp)
add_library(entrain_calibrate_core STATIC
  ${ENTRAIN_CALIBRATE_CORE_IO_SOURCES}
  core/execute.cpp)
add_library(entrain::calibrate_core ALIAS entrain_calibrate_core)
target_include_directories(entrain_calibrate_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_calibrate_core
  PUBLIC entrain_calibrate_fit entrain::common nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads
  PRIVATE entrain::entrain entrain_warnings)
target_compile_definitions(entrain_calibrate_core PRIVATE
  ENTRAIN_CALIBRATE_VERSION="${PROJECT_VERSION}")
entrain_sanitize_io_sources_at_O0(${ENTRAIN_CALIBRATE_CORE_IO_SOURCES})
if(ENTRAIN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(entrain_calibrate_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(entrain_calibrate_core PUBLIC ENTRAIN_HAVE_MPI=1)
endif()

# app/: the command, with the DEM runner (the one place calibrate meets dem/).
add_executable(entrain-calibrate
  app/main.cpp
  app/dem_runner.cpp)
target_link_libraries(entrain-calibrate PRIVATE entrain_calibrate_core entrain_dem entrain_warnings)

# study/: the accuracy-cost study (docs/accuracy.md), its library and its command.
add_subdirectory(study)
