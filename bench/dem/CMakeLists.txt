# DEM engine benchmarks: cost per particle-step of each effect set, and thread scaling.
add_executable(entrain_dem_bench bench_effects.cpp)
target_link_libraries(entrain_dem_bench PRIVATE entrain_dem_core benchmark::benchmark entrain_warnings)
