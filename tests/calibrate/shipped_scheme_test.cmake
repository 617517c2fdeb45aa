# The shipped DEM-calibrated scheme is the fit of its shipped store: `entrain-calibrate fit` on a
# copy of data/table2 gives schemes/entrain-table2.json's materials and settings to the digit.
# The test's command skips it (exit 77) while the campaign is unfinished and no scheme is
# shipped. Args: CAL, SRC, WORK.
cmake_minimum_required(VERSION 3.19)
set(SCHEME ${SRC}/schemes/entrain-table2.json)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${SRC}/data/table2/ DESTINATION ${WORK}/t2)
execute_process(COMMAND ${CAL} fit --out ${WORK}/t2 --no-report RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fit of data/table2 failed (${rc}):\n${err}")
endif()
file(READ ${SCHEME} shipped)
file(READ ${WORK}/t2/scheme.json fresh)
foreach(part materials "provenance;settings")
  string(JSON a GET "${shipped}" ${part})
  string(JSON b GET "${fresh}" ${part})
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "schemes/entrain-table2.json (${part}) is not the fit of data/table2; rerun scripts/publish-table2.sh -")
  endif()
endforeach()
message(STATUS "schemes/entrain-table2.json is the fit of data/table2")
