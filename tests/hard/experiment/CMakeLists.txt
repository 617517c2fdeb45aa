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
# One process for all of them: three cases use the sand bed's threshold, which the test file
# measures once per process (the threshold search is most of each case's time; per-case
# processes measured it three times). gtest still reports each case.
add_test(NAME HardExperiment COMMAND entrain_experiment_hard_tests)
# COST: the longest test of the suite starts first, also in a fresh build tree, which has no
# measured costs for ctest -j to order by (it would otherwise start among the last).
set_tests_properties(HardExperiment PROPERTIES LABELS "hard" TIMEOUT 2700 COST 10000)
