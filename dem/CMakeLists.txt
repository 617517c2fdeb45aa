# entrain_dem: the DEM engine library. Sources are picked up by folder so that the layout
# (core/, contact/, fluid/, bed/, experiment/, scene/) is the architecture.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP)

file(GLOB_RECURSE ENTRAIN_DEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/contact/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fluid/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bed/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/experiment/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)

if(NOT ENTRAIN_DEM_SOURCES)
  return()  # nothing written yet
endif()

add_library(entrain_dem STATIC ${ENTRAIN_DEM_SOURCES})
add_library(entrain::dem ALIAS entrain_dem)
# Headers are included as "dem/core/...", "dem/fluid/..." from the repository root.
target_include_directories(entrain_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(entrain_dem PUBLIC nlohmann_json::nlohmann_json PRIVATE entrain_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(entrain_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
# sqrt is never called on negative values in the kernels: let it inline without the errno path.
target_compile_options(entrain_dem PRIVATE -fno-math-errno)
# The pair kernels: no contraction into FMA, so that the scalar pass (force_pass.cpp) and the
# vectorised pass in every ISA perform the same correctly rounded operations (bit-identical
# forces). The pass is compiled once per ISA and chosen at run time (core/pair_pass.cpp);
# -fno-trapping-math only lets the vectoriser evaluate both sides of a select (values unchanged).
set(ENTRAIN_PAIR_PASS_FLAGS -ffp-contract=off -fno-trapping-math)
# The engine's own sources (force pass, walls, neighbour list, integrator, queries, state): no
# contraction either, so that the scalar pass and the wall pass round as the vectorised pass does
# and every other expression gives the same bits whatever the target's FMA support.
set(ENTRAIN_ENGINE_SOURCES engine.cpp force_pass.cpp walls.cpp neighbour_list.cpp integrator.cpp
  diagnostics.cpp state_file.cpp)
list(TRANSFORM ENTRAIN_ENGINE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/core/)
set_source_files_properties(${ENTRAIN_ENGINE_SOURCES} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/pair_pass_baseline.cpp
  PROPERTIES COMPILE_OPTIONS "${ENTRAIN_PAIR_PASS_FLAGS}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64|i.86")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/pair_pass_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "${ENTRAIN_PAIR_PASS_FLAGS};-mavx2")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/pair_pass_avx512.cpp
    PROPERTIES COMPILE_OPTIONS
    "${ENTRAIN_PAIR_PASS_FLAGS};-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mprefer-vector-width=512")
endif()

if(ENTRAIN_NATIVE_ARCH)
  # Every source but the pair passes, whose ISA is their own (above): the baseline copy stays
  # the portable reference (it has no AVX-512 path to compile). APPEND keeps the engine sources'
  # -ffp-contract=off, so the scalar pass still matches the vectorised ones bit for bit.
  set(ENTRAIN_DEM_NATIVE_SOURCES ${ENTRAIN_DEM_SOURCES})
  list(FILTER ENTRAIN_DEM_NATIVE_SOURCES EXCLUDE REGEX "core/pair_pass_(baseline|avx2|avx512)\\.cpp$")
  set_property(SOURCE ${ENTRAIN_DEM_NATIVE_SOURCES} APPEND PROPERTY COMPILE_OPTIONS -march=native)
endif()

# Commands: one main file per command in app/ (entrain-dem, entrain-experiment, ...).
file(GLOB ENTRAIN_DEM_APPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*_main.cpp)
foreach(app_src ${ENTRAIN_DEM_APPS})
  get_filename_component(app_name ${app_src} NAME_WE)
  string(REPLACE "_main" "" app_name ${app_name})
  string(REPLACE "_" "-" app_name ${app_name})
  add_executable(entrain-${app_name} ${app_src})
  target_link_libraries(entrain-${app_name} PRIVATE entrain_dem CLI11::CLI11 entrain_warnings)
endforeach()
entrain_sanitize_io_sources_at_O0(${ENTRAIN_DEM_APPS}
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/scene.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/experiment/case_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bed/bed_cache.cpp)
