# Benchmarks of calibrate/: the fitting step against the DEM it follows. The fitting library is
# built with the tools (ENTRAIN_BUILD_TOOLS).
if(NOT ENTRAIN_BUILD_TOOLS)
  return()
endif()
add_executable(bench_calibrate_fit bench_fit.cpp)
target_include_directories(bench_calibrate_fit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_calibrate_fit PRIVATE entrain_calibrate_fit benchmark::benchmark entrain_warnings)
