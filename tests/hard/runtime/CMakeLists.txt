# Hard cases of the runtime (issue 6): every test carries the label "hard".
add_executable(entrain_hard_runtime test_hard_runtime.cpp)
target_link_libraries(entrain_hard_runtime PRIVATE entrain::entrain GTest::gtest_main entrain_warnings)
target_compile_definitions(entrain_hard_runtime PRIVATE ENTRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(entrain_hard_runtime TEST_PREFIX "hard.runtime." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "hard" TIMEOUT 300)
