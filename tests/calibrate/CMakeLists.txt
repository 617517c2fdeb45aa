# Tests of calibrate/ (issue 5). Fast: the whole folder runs in well under a minute.
add_executable(test_calibrate_fit test_fit.cpp)
target_include_directories(test_calibrate_fit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_calibrate_fit PRIVATE entrain_calfit GTest::gtest_main entrain_warnings)
gtest_discover_tests(test_calibrate_fit PROPERTIES LABELS calibrate)
