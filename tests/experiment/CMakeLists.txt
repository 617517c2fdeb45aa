# Tests of the seed's entrainment experiment: fluid pieces, bed, take-off, threshold, rate.
file(GLOB ENTRAIN_EXP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT TARGET entrain_dem OR NOT ENTRAIN_EXP_TEST_SOURCES)
  return()
endif()
add_executable(entrain_experiment_tests ${ENTRAIN_EXP_TEST_SOURCES})
target_link_libraries(entrain_experiment_tests PRIVATE entrain_dem GTest::gtest GTest::gtest_main
                      entrain_warnings)
gtest_discover_tests(entrain_experiment_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "experiment")
# One bed cache for the test processes of this build tree (see test_bed.cpp).
target_compile_definitions(entrain_experiment_tests PRIVATE
  ENTRAIN_EXP_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/bed-cache")
