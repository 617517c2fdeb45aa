# Runtime benchmarks: launch vectors per second against a GSL baseline, and the
# distribution error of each transform variant. GSL serves only these programs.
find_package(GSL REQUIRED)
add_executable(entrain_bench_runtime bench_launch.cpp)
target_link_libraries(entrain_bench_runtime PRIVATE entrain::entrain benchmark::benchmark GSL::gsl
                      entrain_warnings)
add_executable(entrain_runtime_variants variant_accuracy.cpp)
target_link_libraries(entrain_runtime_variants PRIVATE entrain::entrain GSL::gsl entrain_warnings)
