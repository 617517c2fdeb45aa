# The DEM engine and the seed's entrainment experiment: one library per folder, each linking only
# the folders below it (docs/architecture.md draws the arrows). Headers are included by their path
# from the repository root ("dem/core/engine.hpp"); each library makes only its own folder
# includable (cmake/EntrainPart.cmake), so an include the arrows do not allow fails to build.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP)

# Every DEM library's private options: sqrt is never called on negative values in the kernels,
# so it may inline without the errno path; ENTRAIN_NATIVE_ARCH adds -march=native (the pair
# passes keep their own ISA, dem/core/CMakeLists.txt).
function(entrain_dem_options target)
  target_compile_options(${target} PRIVATE -fno-math-errno)
  if(ENTRAIN_NATIVE_ARCH AND NOT target STREQUAL entrain_dem_core)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

add_subdirectory(contact)
add_subdirectory(core)
add_subdirectory(fluid)
add_subdirectory(bed)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(experiment)
add_subdirectory(app)
