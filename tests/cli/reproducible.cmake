# `vigil run --reproducible` twice on the same scenario: mission.json must be byte-identical, and
# `vigil check` must accept it (ctest: tests/CMakeLists.txt).
#   VIGIL, WORK_DIR, SCENARIO
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
foreach(run a b)
  execute_process(COMMAND "${VIGIL}" run "${SCENARIO}" --out "${WORK_DIR}/${run}" --quiet
                          --reproducible
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vigil run (${run}) exited with ${rc}:\n${err}")
  endif()
endforeach()
file(SHA256 "${WORK_DIR}/a/mission.json" ha)
file(SHA256 "${WORK_DIR}/b/mission.json" hb)
if(NOT ha STREQUAL hb)
  message(FATAL_ERROR "mission.json differs between two --reproducible runs "
                      "(${WORK_DIR}/a, ${WORK_DIR}/b)")
endif()
file(READ "${WORK_DIR}/a/mission.json" json)
foreach(key wall_time_s planning_wall_time wall_time min median p90 max)
  string(REGEX MATCHALL "\"${key}\": [^,\n}]+" values "${json}")
  foreach(v IN LISTS values)
    # min/median/p90/max: only metrics.solve_time has keys of these names.
    if(NOT v STREQUAL "\"${key}\": 0.0")
      message(FATAL_ERROR "--reproducible left a wall-clock value in mission.json: ${v}")
    endif()
  endforeach()
endforeach()
file(SHA256 "${WORK_DIR}/a/samples.csv" ca)
file(SHA256 "${WORK_DIR}/b/samples.csv" cb)
if(NOT ca STREQUAL cb)
  message(FATAL_ERROR "samples.csv differs between two --reproducible runs")
endif()
# The replay page embeds no wall-clock field: the same bytes, --reproducible or not.
file(SHA256 "${WORK_DIR}/a/replay.html" ra)
file(SHA256 "${WORK_DIR}/b/replay.html" rb)
if(NOT ra STREQUAL rb)
  message(FATAL_ERROR "replay.html differs between two --reproducible runs")
endif()
message(STATUS "ok: two --reproducible runs gave identical files")
