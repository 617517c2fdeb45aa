# Benchmarks of calibrate/ (issue 5): the fitting step against the DEM it follows.
if(NOT TARGET entrain_calfit)
  return()
endif()
add_executable(bench_calibrate_fit bench_fit.cpp)
target_include_directories(bench_calibrate_fit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_calibrate_fit PRIVATE entrain_calfit benchmark::benchmark entrain_warnings)
