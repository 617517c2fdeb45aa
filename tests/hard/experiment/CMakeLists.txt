# Hard cases of the entrainment experiment (ctest -L hard): violent wind, the threshold itself,
# snow. Each test carries the label "hard".
add_executable(entrain_experiment_hard_tests test_hard_experiment.cpp)
target_link_libraries(entrain_experiment_hard_tests PRIVATE entrain_dem_experiment GTest::gtest
                      GTest::gtest_main entrain_warnings)
# The engine builds a bed bit for bit alike in every build (no FMA contraction, the same pass
# per CPU), so a tree may take its hard-case beds from another's cache: scripts/test.sh points
# the sanitized tree at the release tree's, which has just built them, and checks that the bed
# the sanitized tree builds for its own tests is byte-for-byte the release tree's.
set(ENTRAIN_HARD_BED_CACHE "${CMAKE_CURRENT_BINARY_DIR}/bed-cache" CACHE PATH
    "Bed cache directory of the hard experiment tests")
target_compile_definitions(entrain_experiment_hard_tests PRIVATE
  ENTRAIN_EXP_HARD_CACHE="${ENTRAIN_HARD_BED_CACHE}")
# One process for all of them: three cases use the sand bed's threshold, which the test file
# measures once per process (the threshold search is most of each case's time; per-case
# processes measured it three times). gtest still reports each case.
add_test(NAME HardExperiment COMMAND entrain_experiment_hard_tests)
# COST: the longest test of the suite starts first, also in a fresh build tree, which has no
# measured costs for ctest -j to order by (it would otherwise start among the last).
set_tests_properties(HardExperiment PROPERTIES LABELS "hard" TIMEOUT 2700 COST 10000)
