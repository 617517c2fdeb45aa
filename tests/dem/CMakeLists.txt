# DEM engine tests (issue 3): contact law against analytics, bonds, periodic box, scenes, state.
if(NOT TARGET entrain_dem)
  return()
endif()
file(GLOB ENTRAIN_DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(entrain_dem_tests ${ENTRAIN_DEM_TEST_SOURCES})
target_link_libraries(entrain_dem_tests PRIVATE entrain_dem GTest::gtest_main entrain_warnings)
target_compile_definitions(entrain_dem_tests PRIVATE
  ENTRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(entrain_dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dem")
if(TARGET entrain-dem)
  add_test(NAME dem.cli.smoke
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:entrain-dem>
            -DSCENE=${PROJECT_SOURCE_DIR}/scenes/dem/smoke.json
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-smoke
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.cmake)
  set_tests_properties(dem.cli.smoke PROPERTIES LABELS "dem")
endif()
