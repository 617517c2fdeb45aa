# Installs entrain to a temporary prefix, then builds and runs the examples against the installed
# tree twice: through find_package(entrain) (CMake) and through pkg-config (make-style hosts).
# Also checks that libentrain needs no GPL library (GSL) and exports only entrain_* symbols.
cmake_minimum_required(VERSION 3.16)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/entrain/entrain.h include/entrain/entrain.hpp include/entrain/status.def
          include/entrain/version.h share/entrain/fortran/entrain.f90
          share/entrain/schemes/jia-wang-table3.json)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(GLOB_RECURSE cfg ${prefix}/*/entrainConfigVersion.cmake)
file(GLOB_RECURSE pc ${prefix}/*/entrain.pc)
file(GLOB_RECURSE so ${prefix}/*/libentrain.so)
if(NOT cfg OR NOT pc)
  message(FATAL_ERROR "missing entrainConfigVersion.cmake or entrain.pc under ${prefix}")
endif()

if(so)
  run(readelf -d ${so})
  if(run_out MATCHES "gsl")
    message(FATAL_ERROR "libentrain links GSL (GPL):\n${run_out}")
  endif()
  run(nm -D --defined-only ${so})
  string(REGEX MATCHALL "\n[0-9a-f]+ [TDBRW] ([^\n]+)" syms "\n${run_out}")
  foreach(s ${syms})
    if(NOT s MATCHES " entrain_")
      message(FATAL_ERROR "exported symbol outside the C API: ${s}")
    endif()
  endforeach()
endif()

# 1. CMake host.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/runtime/consumer -B ${WORK_DIR}/consumer
    -DCMAKE_PREFIX_PATH=${prefix} -DEXAMPLE_DIR=${SOURCE_DIR}/examples
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCONSUMER_SANITIZE=${SANITIZE})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer_c --steps 2)
# The DEM-calibrated Table 2 scheme, once shipped, installs beside the default and loads through
# the installed API for both materials.
if(EXISTS ${SOURCE_DIR}/schemes/entrain-table2.json)
  set(table2 ${prefix}/share/entrain/schemes/entrain-table2.json)
  if(NOT EXISTS ${table2})
    message(FATAL_ERROR "not installed: share/entrain/schemes/entrain-table2.json")
  endif()
  run(${WORK_DIR}/consumer/consumer_c --scheme ${table2} --steps 1)
  run(${WORK_DIR}/consumer/consumer_c --scheme ${table2} --material snow --steps 1 --u-star 0.3)
endif()
run(${WORK_DIR}/consumer/consumer_cpp --threads 2)
if(NOT run_out MATCHES "bit-identical")
  message(FATAL_ERROR "consumer_cpp: ${run_out}")
endif()

# 2. pkg-config host.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG)
  get_filename_component(pcdir ${pc} DIRECTORY)
  set(ENV{PKG_CONFIG_PATH} ${pcdir})
  run(${PKG_CONFIG} --cflags entrain)
  string(STRIP "${run_out}" cflags)
  run(${PKG_CONFIG} --libs entrain)
  string(STRIP "${run_out}" libs)
  separate_arguments(cflags UNIX_COMMAND "${cflags}")
  separate_arguments(libs UNIX_COMMAND "${libs}")
  set(san "")
  if(SANITIZE)
    set(san -fsanitize=address,undefined)
  endif()
  string(REGEX REPLACE "^-L" "" libdir "${libs}")
  list(GET libdir 0 libdir)
  run(${C_COMPILER} ${san} ${cflags} ${SOURCE_DIR}/examples/saltation_step.c -o ${WORK_DIR}/pc_host
      ${libs} -lm -Wl,-rpath,${libdir})
  run(${WORK_DIR}/pc_host --steps 1)
endif()
message(STATUS "installed entrain consumed by CMake and pkg-config hosts")
