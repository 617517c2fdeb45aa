# The accuracy-cost study (issue 6, docs/accuracy.md): library, entrain-study command, tests.
file(GLOB ENTRAIN_STUDY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/study.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study_run.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study_report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study_cli.cpp)
if(NOT TARGET entrain_calibrate)
  return()
endif()
add_library(entrain_study STATIC ${ENTRAIN_STUDY_SOURCES})
target_include_directories(entrain_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_study PUBLIC entrain_calibrate entrain_calfit PRIVATE entrain_warnings)
foreach(io study study_run study_report study_cli)
  entrain_sanitize_io_sources_at_O0(${CMAKE_CURRENT_SOURCE_DIR}/${io}.cpp)
endforeach()

# The command runs the calibration's own DEM runner (calibrate/app/dem_runner.cpp).
if(TARGET entrain_dem AND EXISTS ${PROJECT_SOURCE_DIR}/calibrate/app/dem_runner.cpp)
  add_executable(entrain-study
    ${CMAKE_CURRENT_SOURCE_DIR}/study_main.cpp
    ${PROJECT_SOURCE_DIR}/calibrate/app/dem_runner.cpp)
  target_link_libraries(entrain-study PRIVATE entrain_study entrain_dem entrain_warnings)
endif()

if(ENTRAIN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(test_calibrate_study ${CMAKE_CURRENT_SOURCE_DIR}/tests/study_test.cpp)
  entrain_sanitize_io_sources_at_O0(${CMAKE_CURRENT_SOURCE_DIR}/tests/study_test.cpp)
  target_link_libraries(test_calibrate_study PRIVATE entrain_study GTest::gtest_main entrain_warnings)
  gtest_discover_tests(test_calibrate_study
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS calibrate TIMEOUT 60)
endif()
