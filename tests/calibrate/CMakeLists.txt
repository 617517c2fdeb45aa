# Tests of calibrate/: one executable per part (fit, core, study) and the command-level test.
# Fast: the whole folder runs in well under a minute. The parts' libraries are built with the
# tools (ENTRAIN_BUILD_TOOLS), which tests/CMakeLists.txt requires for this folder.
set(ENTRAIN_CAL_TEST_DEFS ENTRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(test_calibrate_fit test_fit.cpp test_forms.cpp test_published_thresholds.cpp test_rate_threshold.cpp)
entrain_include_root(test_calibrate_fit PRIVATE tests/calibrate)
target_link_libraries(test_calibrate_fit PRIVATE entrain_calibrate_fit GTest::gtest_main entrain_warnings)
gtest_discover_tests(test_calibrate_fit PROPERTIES LABELS calibrate)

add_executable(test_calibrate_core test_campaign.cpp test_pipeline.cpp)
entrain_sanitize_io_sources_at_O0(test_campaign.cpp test_pipeline.cpp)
entrain_include_root(test_calibrate_core PRIVATE tests/calibrate)
target_compile_definitions(test_calibrate_core PRIVATE ${ENTRAIN_CAL_TEST_DEFS})
target_link_libraries(test_calibrate_core PRIVATE entrain_calibrate_core entrain::entrain GTest::gtest_main entrain_warnings)
gtest_discover_tests(test_calibrate_core PROPERTIES LABELS calibrate)

# TEST-ONLY: the command line with the synthetic runner, for the command-level tests.
add_executable(entrain-calibrate-synthetic synthetic_calibrate_main.cpp)
entrain_include_root(entrain-calibrate-synthetic PRIVATE tests/calibrate)
target_link_libraries(entrain-calibrate-synthetic PRIVATE entrain_calibrate_core entrain_warnings)

find_program(ENTRAIN_MPIRUN NAMES mpirun mpiexec)
set(ENTRAIN_CAL_MPI_TEST OFF)
if(ENTRAIN_MPI AND ENTRAIN_MPIRUN)
  set(ENTRAIN_CAL_MPI_TEST ON)
endif()
set(ENTRAIN_CAL_DEM_EXE "")
# The tiny real DEM campaign runs in the plain builds; under ASan + UBSan the DEM is some 10x
# slower, and its engine has its own sanitized tests (tests/dem), so it is left out there.
if(NOT ENTRAIN_SANITIZE)
  set(ENTRAIN_CAL_DEM_EXE $<TARGET_FILE:entrain-calibrate>)
endif()
add_test(NAME calibrate.cli
  COMMAND ${CMAKE_COMMAND}
    -DSYNTH=$<TARGET_FILE:entrain-calibrate-synthetic>
    -DDEM=${ENTRAIN_CAL_DEM_EXE}
    -DMPIRUN=${ENTRAIN_MPIRUN}
    -DWITH_MPI=${ENTRAIN_CAL_MPI_TEST}
    -DSRC=${PROJECT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli-work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
set_tests_properties(calibrate.cli PROPERTIES LABELS calibrate TIMEOUT 300)

# The shipped scheme is the fit of the shipped store: a check of data, run in the plain builds
# (the fit's code has its sanitized unit tests; under ASan the fit of the whole store costs
# minutes of CI for no further memory check).
if(NOT ENTRAIN_SANITIZE)
  add_test(NAME calibrate.shipped_table2_scheme
    COMMAND ${CMAKE_COMMAND} -DCAL=$<TARGET_FILE:entrain-calibrate> -DSRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/shipped-scheme-work -P ${CMAKE_CURRENT_SOURCE_DIR}/shipped_scheme_test.cmake)
  set_tests_properties(calibrate.shipped_table2_scheme PROPERTIES LABELS calibrate TIMEOUT 300)
endif()

add_subdirectory(study)
