# Hard cases of the runtime: every test carries the label "hard".
add_executable(entrain_hard_runtime test_hard_runtime.cpp)
target_link_libraries(entrain_hard_runtime PRIVATE entrain::entrain GTest::gtest_main entrain_warnings)
target_compile_definitions(entrain_hard_runtime PRIVATE ENTRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The limit only catches a hang. Sanitized, the 1e8-element case takes about 6 times as long as
# in release (some 3 minutes on 2 cores), too close to 300 s for a slower CI machine.
if(ENTRAIN_SANITIZE)
  set(ENTRAIN_HARD_RUNTIME_TIMEOUT 900)
else()
  set(ENTRAIN_HARD_RUNTIME_TIMEOUT 300)
endif()
gtest_discover_tests(entrain_hard_runtime TEST_PREFIX "hard.runtime." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS "hard" TIMEOUT ${ENTRAIN_HARD_RUNTIME_TIMEOUT})
