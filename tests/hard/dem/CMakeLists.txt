# Hard cases of the DEM engine: extreme stiffness, time steps, cohesion, impacts,
# overlaps, fast periodic crossings, top wall, polydispersity. ctest -L hard.
add_executable(entrain_dem_hard_tests test_dem_hard.cpp)
target_link_libraries(entrain_dem_hard_tests PRIVATE entrain_dem_scene entrain_dem_core GTest::gtest_main entrain_warnings)
target_include_directories(entrain_dem_hard_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/dem)
gtest_discover_tests(entrain_dem_hard_tests TEST_PREFIX "hard.dem." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "hard")
