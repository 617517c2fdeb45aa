# Tests of the bed (dem/bed/): packing metrics, the bed procedure, the bed cache.
add_executable(entrain_dem_bed_tests test_bed.cpp)
target_link_libraries(entrain_dem_bed_tests PRIVATE entrain_dem_bed GTest::gtest GTest::gtest_main
                      entrain_warnings)
gtest_discover_tests(entrain_dem_bed_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "experiment")
# One bed cache for the test processes of this build tree, shared with tests/dem/experiment.
target_compile_definitions(entrain_dem_bed_tests PRIVATE
  ENTRAIN_EXP_TEST_CACHE="${PROJECT_BINARY_DIR}/tests/dem/bed-cache")
