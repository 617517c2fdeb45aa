# Hard cases of the entrainment experiment (ctest -L hard): violent wind, the threshold itself,
# snow. Each test carries the label "hard".
if(NOT TARGET entrain_dem)
  return()
endif()
add_executable(entrain_experiment_hard_tests test_hard_experiment.cpp)
target_link_libraries(entrain_experiment_hard_tests PRIVATE entrain_dem GTest::gtest
                      GTest::gtest_main entrain_warnings)
target_compile_definitions(entrain_experiment_hard_tests PRIVATE
  ENTRAIN_EXP_HARD_CACHE="${CMAKE_CURRENT_BINARY_DIR}/bed-cache")
gtest_discover_tests(entrain_experiment_hard_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "hard" TIMEOUT 900)
