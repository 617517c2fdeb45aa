# entrain_dem_core: value types, grains, neighbour list, walls, force pass, integrator,
# diagnostics, state file, engine configuration, resting pairs and sleeping grains.
set(ENTRAIN_ENGINE_SOURCES engine.cpp force_pass.cpp walls.cpp neighbour_list.cpp integrator.cpp
  diagnostics.cpp state_file.cpp resting_pairs.cpp grain_sleep.cpp)
set(ENTRAIN_PAIR_PASS_SOURCES pair_pass_baseline.cpp pair_pass_avx2.cpp pair_pass_avx512.cpp)
entrain_part_library(entrain_dem_core dem/core
  SOURCES config.cpp pair_pass.cpp ${ENTRAIN_ENGINE_SOURCES} ${ENTRAIN_PAIR_PASS_SOURCES}
  DEPENDS entrain_dem_contact entrain_common)
if(OpenMP_CXX_FOUND)
  target_link_libraries(entrain_dem_core PUBLIC OpenMP::OpenMP_CXX)
endif()
entrain_dem_options(entrain_dem_core)

# The pair kernels: no contraction into FMA, so that the scalar pass (force_pass.cpp) and the
# vectorised pass in every ISA perform the same correctly rounded operations (bit-identical
# forces). The pass is compiled once per ISA and chosen at run time (pair_pass.cpp);
# -fno-trapping-math only lets the vectoriser evaluate both sides of a select (values unchanged).
set(ENTRAIN_PAIR_PASS_FLAGS -ffp-contract=off -fno-trapping-math)
# The engine's own sources (force pass, walls, neighbour list, integrator, queries, state): no
# contraction either, so that the scalar pass and the wall pass round as the vectorised pass does
# and every other expression gives the same bits whatever the target's FMA support.
set_source_files_properties(${ENTRAIN_ENGINE_SOURCES} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
set_source_files_properties(pair_pass_baseline.cpp PROPERTIES COMPILE_OPTIONS "${ENTRAIN_PAIR_PASS_FLAGS}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64|i.86")
  set_source_files_properties(pair_pass_avx2.cpp
    PROPERTIES COMPILE_OPTIONS "${ENTRAIN_PAIR_PASS_FLAGS};-mavx2")
  set_source_files_properties(pair_pass_avx512.cpp
    PROPERTIES COMPILE_OPTIONS
    "${ENTRAIN_PAIR_PASS_FLAGS};-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mprefer-vector-width=512")
endif()
if(ENTRAIN_NATIVE_ARCH)
  # Every source but the pair passes, whose ISA is their own (above): the baseline copy stays
  # the portable reference (it has no AVX-512 path to compile). APPEND keeps the engine sources'
  # -ffp-contract=off, so the scalar pass still matches the vectorised ones bit for bit.
  set_property(SOURCE config.cpp pair_pass.cpp ${ENTRAIN_ENGINE_SOURCES}
    APPEND PROPERTY COMPILE_OPTIONS -march=native)
endif()
