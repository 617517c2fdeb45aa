# calibrate/: campaigns -> DEM cases -> fits -> scheme + report (issue 5).
find_package(GSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The fitting code alone (GSL), so that its tests need neither DEM nor campaigns.
file(GLOB ENTRAIN_CALFIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fit/*.cpp)
add_library(entrain_calfit STATIC ${ENTRAIN_CALFIT_SOURCES})
target_include_directories(entrain_calfit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_calfit PUBLIC GSL::gsl PRIVATE entrain_warnings)

# Campaigns, result store, execution (threads, shards, MPI), scheme writer, report, command
# line. Runner-agnostic: the DEM runner is linked into the executable only, so the tests can
# drive the same code with a synthetic runner.
file(GLOB ENTRAIN_CALIBRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
if(NOT ENTRAIN_CALIBRATE_SOURCES)
  return()
endif()
add_library(entrain_calibrate STATIC ${ENTRAIN_CALIBRATE_SOURCES})
target_include_directories(entrain_calibrate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_calibrate
  PUBLIC entrain_calfit nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads
  PRIVATE entrain::entrain entrain_warnings)
target_compile_definitions(entrain_calibrate PRIVATE
  ENTRAIN_CALIBRATE_VERSION="${PROJECT_VERSION}")
foreach(io cli campaign store results scheme_writer report)
  entrain_sanitize_io_sources_at_O0(${CMAKE_CURRENT_SOURCE_DIR}/core/${io}.cpp)
endforeach()
if(ENTRAIN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(entrain_calibrate PUBLIC MPI::MPI_CXX)
  target_compile_definitions(entrain_calibrate PUBLIC ENTRAIN_HAVE_MPI=1)
endif()

# The executable needs the experiment layer of the DEM library.
if(TARGET entrain_dem AND EXISTS ${PROJECT_SOURCE_DIR}/dem/experiment/entrainment_case.hpp
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
  add_executable(entrain-calibrate
    ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/app/dem_runner.cpp)
  target_link_libraries(entrain-calibrate PRIVATE entrain_calibrate entrain_dem entrain_warnings)
  set(ENTRAIN_CALIBRATE_HAS_EXE ON PARENT_SCOPE)
endif()

# The accuracy-cost study (issue 6) lives in its own folder with its own command.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/study/CMakeLists.txt)
  add_subdirectory(study)
endif()
