# Benchmarks of the entrainment experiment: drag evaluation, wind steps with and without the
# frozen deep grains (the same bed, side by side in one run).
add_executable(entrain_experiment_bench bench_experiment.cpp)
target_link_libraries(entrain_experiment_bench PRIVATE entrain_dem_experiment entrain_dem_fluid benchmark::benchmark
                      entrain_warnings)
target_compile_definitions(entrain_experiment_bench PRIVATE
  ENTRAIN_EXP_BENCH_CACHE="${CMAKE_CURRENT_BINARY_DIR}/bed-cache")
