# Command-level test of entrain-calibrate, with the TEST-ONLY synthetic runner:
# one process, two shards + merge, a kill and resume, a changed campaign refused, and (MPI
# builds) mpirun -n 2, all giving the same scheme. Args: SYNTH, DEM, MPIRUN, WITH_MPI, SRC, WORK.
cmake_minimum_required(VERSION 3.19)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

set(CAMPAIGN [=[{
  "format": "entrain-campaign", "version": 1, "name": "cli-tiny",
  "materials": ["sand", "snow"], "diameters_um": [200, 300], "cohesions_G": [0, 5],
  "u_star": {"relative_to_threshold": [1.3, 1.8, 2.4]}, "repeats": 3, "seed": 11,
  "accuracy": "quick", "fit": {"bootstrap_replicates": 200, "bootstrap_seed": 3}
}]=])
file(WRITE ${WORK}/campaign.json "${CAMPAIGN}")

function(run_ok name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: exit ${rc}\n${out}\n${err}")
  endif()
  set(LAST_ERR "${err}" PARENT_SCOPE)
endfunction()

function(materials_of dir outvar)
  if(NOT EXISTS ${dir}/scheme.json)
    message(FATAL_ERROR "no scheme in ${dir}")
  endif()
  file(READ ${dir}/scheme.json text)
  string(JSON m GET "${text}" materials)
  # The provenance's settings too (campaign, its hash and file, cases, bootstrap): every way of
  # finishing a campaign names the file it was started from, a merge included.
  string(JSON settings GET "${text}" provenance settings)
  set(${outvar} "${m}\n${settings}" PARENT_SCOPE)
endfunction()

function(expect_same_scheme a b what)
  materials_of(${a} ma)
  materials_of(${b} mb)
  if(NOT ma STREQUAL mb)
    message(FATAL_ERROR "${what}: the scheme differs from the single-process one\n${ma}\n---\n${mb}")
  endif()
  message(STATUS "${what}: same scheme as one process")
endfunction()

# 1. one process
run_ok(single ${SYNTH} run ${WORK}/campaign.json --out ${WORK}/single --threads 2 --progress-interval 0.2)
if(NOT LAST_ERR MATCHES "cases done" OR NOT LAST_ERR MATCHES "ETA")
  message(FATAL_ERROR "no progress lines on stderr:\n${LAST_ERR}")
endif()
# It says the domain of the scheme it wrote, per material.
if(NOT LAST_ERR MATCHES "calibrated domain of sand: d 200-300 um \\(200, 300\\), F_phi 0-5 G \\(0, 5\\), u\\*/u\\*t 1.3-2.4, u\\* [0-9.]+-[0-9.]+ m/s"
   OR NOT LAST_ERR MATCHES "calibrated domain of snow: d 200-300 um")
  message(FATAL_ERROR "run did not say the scheme's domain:\n${LAST_ERR}")
endif()
if(NOT EXISTS ${WORK}/single/report/summary.md OR NOT EXISTS ${WORK}/single/report/fig6_rate_vs_ustar.csv)
  message(FATAL_ERROR "run did not write the report")
endif()
string(JSON nsand LENGTH "${CAMPAIGN}" materials)
materials_of(${WORK}/single single_m)
string(JSON rate GET "${single_m}" sand rate)
message(STATUS "single: sand rate law ${rate}")

# 2. two shards, then merge
run_ok(shard0 ${SYNTH} run ${WORK}/campaign.json --shard 0/2 --out ${WORK}/s0 --threads 1)
if(NOT LAST_ERR MATCHES "run the other shards")
  message(FATAL_ERROR "shard 0 did not say the campaign is incomplete:\n${LAST_ERR}")
endif()
run_ok(shard1 ${SYNTH} run ${WORK}/campaign.json --shard 1/2 --out ${WORK}/s1 --threads 1)
file(GLOB c0 ${WORK}/s0/cases/*.json)
file(GLOB c1 ${WORK}/s1/cases/*.json)
list(LENGTH c0 n0)
list(LENGTH c1 n1)
math(EXPR nsum "${n0} + ${n1}")
if(NOT nsum EQUAL 24 OR n0 EQUAL 0 OR n1 EQUAL 0)
  message(FATAL_ERROR "shards hold ${n0} + ${n1} cases, expected 24 split over both")
endif()
run_ok(merge ${SYNTH} merge --out ${WORK}/merged ${WORK}/s0 ${WORK}/s1 --no-report)
expect_same_scheme(${WORK}/single ${WORK}/merged "two shards + merge")

# 3. killed (SIGKILL after 5 cases) and resumed
execute_process(COMMAND ${CMAKE_COMMAND} -E env ENTRAIN_SYNTHETIC_KILL_AFTER=5
                ${SYNTH} run ${WORK}/campaign.json --out ${WORK}/killed --threads 1
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "the killed run exited 0")
endif()
file(GLOB ck ${WORK}/killed/cases/*.json)
list(LENGTH ck nk)
if(NOT nk EQUAL 5)
  message(FATAL_ERROR "after the kill ${nk} cases are saved, expected 5")
endif()
run_ok(resume ${SYNTH} run ${WORK}/campaign.json --out ${WORK}/killed --threads 2 --no-report)
if(NOT LAST_ERR MATCHES "19 cases run, 5 resumed, 0 failed")
  message(FATAL_ERROR "resume did not run exactly the 19 missing cases:\n${LAST_ERR}")
endif()
expect_same_scheme(${WORK}/single ${WORK}/killed "killed and resumed")

# 4. a changed campaign is refused, never mixed
string(REPLACE "\"cohesions_G\": [0, 5]" "\"cohesions_G\": [0, 6]" CHANGED "${CAMPAIGN}")
file(WRITE ${WORK}/changed.json "${CHANGED}")
execute_process(COMMAND ${SYNTH} run ${WORK}/changed.json --out ${WORK}/single
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "campaign changed")
  message(FATAL_ERROR "a changed campaign was not refused (exit ${rc}):\n${err}")
endif()
file(GLOB cs ${WORK}/single/cases/*.json)
list(LENGTH cs ns)
if(NOT ns EQUAL 24)
  message(FATAL_ERROR "the refused run touched the store (${ns} cases)")
endif()

# 5. bad input names the field
file(WRITE ${WORK}/bad.json [=[{"format": "entrain-campaign", "version": 1, "name": "bad", "materials": ["sand"],
  "diameters_um": [5], "cohesions_G": [0], "u_star": {"absolute_m_s": [0.5]}, "accuracy": "quick"}]=])
execute_process(COMMAND ${SYNTH} run ${WORK}/bad.json --out ${WORK}/bad RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "/diameters_um/0" OR NOT err MATCHES "10, 10000")
  message(FATAL_ERROR "bad campaign not refused with its field and range:\n${err}")
endif()

# 6. report from the saved results alone, and status
# A refit says the domain too.
run_ok(refit ${SYNTH} fit --out ${WORK}/merged --no-report)
if(NOT LAST_ERR MATCHES "calibrated domain of snow: d 200-300 um \\(200, 300\\), F_phi 0-5 G")
  message(FATAL_ERROR "fit did not say the scheme's domain:\n${LAST_ERR}")
endif()
expect_same_scheme(${WORK}/single ${WORK}/merged "refit")
run_ok(report ${SYNTH} report --out ${WORK}/merged)
if(NOT EXISTS ${WORK}/merged/report/summary.md)
  message(FATAL_ERROR "report wrote no summary")
endif()
run_ok(status ${SYNTH} status --out ${WORK}/merged)

# 6a. thresholds: a CSV row per case (24) under a header that names the reference rates; a
# reference rate that is not positive is refused, naming the option.
execute_process(COMMAND ${SYNTH} thresholds --out ${WORK}/merged --rate 10 --rate 1e4
                RESULT_VARIABLE rc OUTPUT_VARIABLE thr ERROR_VARIABLE err)
string(REGEX MATCHALL "\n[a-z]+-d[0-9]+um-c[0-9]+G-r[0-9]," thr_rows "\n${thr}")
list(LENGTH thr_rows n_thr)
if(NOT rc EQUAL 0 OR NOT thr MATCHES "^case,material,d_um,.*,u_star_at_10_per_m2_s_m_s,reading,u_star_at_10000_per_m2_s_m_s,reading\n"
   OR NOT n_thr EQUAL 24)
  message(FATAL_ERROR "thresholds: exit ${rc}, ${n_thr} rows\n${thr}\n${err}")
endif()
execute_process(COMMAND ${SYNTH} thresholds --out ${WORK}/merged --rate 0 RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(rc EQUAL 0 OR NOT err MATCHES "--rate: a reference rate must be > 0")
  message(FATAL_ERROR "thresholds --rate 0: exit ${rc}\n${err}")
endif()

# 6b. estimate: a target cohesion between two measured levels is interpolated between them; a
# measured level (0 G included) uses its own sample.
string(REPLACE "\"cohesions_G\": [0, 5]" "\"cohesions_G\": [0, 2.5, 5]" TARGET_CAMPAIGN "${CAMPAIGN}")
file(WRITE ${WORK}/target.json "${TARGET_CAMPAIGN}")
execute_process(COMMAND ${SYNTH} estimate --out ${WORK}/merged --target ${WORK}/target.json --cores 2
                RESULT_VARIABLE rc OUTPUT_VARIABLE est ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "estimate: exit ${rc}\n${est}\n${err}")
endif()
foreach(row "| sand | 200 | 0 | sand, 200, 0 |" "| sand | 200 | 2.5 | sand, 200, 0-5 |"
            "| sand | 200 | 5 | sand, 200, 5 |")
  string(FIND "${est}" "${row}" at)
  if(at LESS 0)
    message(FATAL_ERROR "estimate: no row '${row}' in\n${est}")
  endif()
endforeach()

# 7. mpirun -n 2
if(WITH_MPI)
  # OpenMPI itself leaks at MPI_Finalize (libmpi, libopen-pal); LeakSanitizer would fail the
  # sanitized build on that, so leak detection is off for the MPI runs only.
  set(ENV{ASAN_OPTIONS} "$ENV{ASAN_OPTIONS}:detect_leaks=0")
  run_ok(mpi ${MPIRUN} -n 2 --allow-run-as-root --oversubscribe -x ASAN_OPTIONS
         ${SYNTH} run ${WORK}/campaign.json --out ${WORK}/mpi --threads 1 --no-report)
  if(NOT LAST_ERR MATCHES "rank 0/2" OR NOT LAST_ERR MATCHES "rank 1/2")
    message(FATAL_ERROR "mpirun -n 2 did not run two ranks:\n${LAST_ERR}")
  endif()
  expect_same_scheme(${WORK}/single ${WORK}/mpi "mpirun -n 2")
else()
  message(STATUS "MPI part skipped (configure with -DENTRAIN_MPI=ON and install OpenMPI)")
endif()

# 8. one tiny real DEM campaign (2 beds of 8d x 8d, 2 u* levels): one process, then two ranks
#    (or two shards without MPI) on the same bed cache, giving the same scheme. The wind is a
#    step: the quick preset's 0.02 s ramp would double these 0.02 s runs.
if(DEM)
  file(WRITE ${WORK}/dem.json [=[{"format": "entrain-campaign", "version": 1, "name": "tiny-dem",
    "materials": ["sand"], "diameters_um": [200], "cohesions_G": [0],
    "u_star": {"relative_to_threshold": [1.4, 2.0]}, "repeats": 2, "seed": 5,
    "accuracy": {"preset": "quick", "overrides": {"box_x_d": 8, "box_y_d": 8, "box_z_d": 16, "grains_per_d2": 6,
      "threshold_window_s": 0.02, "rate_duration_s": 0.02, "rate_transient_s": 0.002, "threshold_rel_tol": 0.25,
      "insert_height_d": 10, "frozen_depth_d": 2, "wind_ramp_s": 0}},
    "fit": {"bootstrap_replicates": 50}}]=])
  run_ok(dem_single ${DEM} run ${WORK}/dem.json --out ${WORK}/dem1 --threads 2 --no-report --bed-cache ${WORK}/beds)
  if(WITH_MPI)
    run_ok(dem_mpi ${MPIRUN} -n 2 --allow-run-as-root --oversubscribe -x ASAN_OPTIONS
           ${DEM} run ${WORK}/dem.json --out ${WORK}/dem2 --threads 1 --no-report --bed-cache ${WORK}/beds)
    expect_same_scheme(${WORK}/dem1 ${WORK}/dem2 "real DEM, mpirun -n 2")
  else()
    run_ok(dem_s0 ${DEM} run ${WORK}/dem.json --shard 0/2 --out ${WORK}/dem2 --threads 1 --no-report --bed-cache ${WORK}/beds)
    run_ok(dem_s1 ${DEM} run ${WORK}/dem.json --shard 1/2 --out ${WORK}/dem2 --threads 1 --no-report --bed-cache ${WORK}/beds)
    expect_same_scheme(${WORK}/dem1 ${WORK}/dem2 "real DEM, two shards in one directory")
  endif()
endif()
