# DEM engine tests, one folder per part: contact/ (the contact law on its own and against
# analytics: collisions, friction, bonds) and core/ (engine mechanics, periodic crossings, the
# pair kernels), one executable whose test names are the suites' own; experiment/, bed/ and
# fluid/ have an executable each.
add_executable(entrain_dem_tests
  contact/test_bonds.cpp contact/test_collision.cpp contact/test_friction.cpp contact/test_law.cpp
  core/test_engine.cpp core/test_kernels.cpp core/test_periodic.cpp core/test_resting_pairs.cpp
  core/test_grain_sleep.cpp)
target_link_libraries(entrain_dem_tests PRIVATE entrain_dem_scene entrain_dem_core GTest::gtest_main entrain_warnings)
target_include_directories(entrain_dem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(entrain_dem_tests PRIVATE
  ENTRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The law's bit-for-bit checks round as the engine's passes do.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/test_law.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
gtest_discover_tests(entrain_dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dem")
add_test(NAME dem.cli.smoke
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:entrain-dem>
          -DSCENE=${PROJECT_SOURCE_DIR}/scenes/dem/smoke.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-smoke
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.cmake)
set_tests_properties(dem.cli.smoke PROPERTIES LABELS "dem")

# The other parts' tests: experiment, bed, fluid.
add_subdirectory(experiment)
add_subdirectory(bed)
add_subdirectory(fluid)
