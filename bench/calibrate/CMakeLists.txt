# Benchmarks of calibrate/: the fitting step against the DEM it follows. The fitting library is
# built with the tools (ENTRAIN_BUILD_TOOLS).
add_executable(bench_calibrate_fit bench_fit.cpp)
entrain_include_root(bench_calibrate_fit PRIVATE tests/calibrate)
target_link_libraries(bench_calibrate_fit PRIVATE entrain_calibrate_fit benchmark::benchmark entrain_warnings)
