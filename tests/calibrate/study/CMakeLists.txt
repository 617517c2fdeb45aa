# Tests of calibrate/study/: the study's computations, its resume logic and its command line.
add_executable(test_calibrate_study study_test.cpp)
entrain_sanitize_io_sources_at_O0(study_test.cpp)
target_link_libraries(test_calibrate_study PRIVATE entrain_calibrate_study entrain::common GTest::gtest_main entrain_warnings)
gtest_discover_tests(test_calibrate_study
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS calibrate TIMEOUT 60)
