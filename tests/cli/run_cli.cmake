# Runs the vigil binary once and checks what it did (ctest: tests/CMakeLists.txt).
#   VIGIL          the binary
#   WORK_DIR       scratch directory of this test (emptied first; the command runs in it)
#   ARGS           the command line, with '|' between arguments (CMake lists do not survive -D)
#   SCENARIO_BASE  optional: a file copied to WORK_DIR/INPUT_NAME (default scenario.yaml) after
#   EDIT1_FROM/EDIT1_TO, …, EDIT5_…   up to five textual replacements (each must match)
#   EXPECT_RC      expected exit code
#   EXPECT_STDERR  optional, '|'-separated: texts stderr must contain
#   EXPECT_STDOUT  optional, '|'-separated: texts stdout must contain
#   ABSENT         optional: a path (relative to WORK_DIR) that must not exist afterwards
#   PRESENT        optional, '|'-separated: paths that must exist afterwards
cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

if(SCENARIO_BASE)
  file(READ "${SCENARIO_BASE}" text)
  foreach(i 1 2 3 4 5)
    if(DEFINED EDIT${i}_FROM)
      string(FIND "${text}" "${EDIT${i}_FROM}" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "edit ${i}: '${EDIT${i}_FROM}' not found in ${SCENARIO_BASE}")
      endif()
      string(REPLACE "${EDIT${i}_FROM}" "${EDIT${i}_TO}" text "${text}")
    endif()
  endforeach()
  if(NOT INPUT_NAME)
    set(INPUT_NAME scenario.yaml)
  endif()
  file(WRITE "${WORK_DIR}/${INPUT_NAME}" "${text}")
endif()

string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${VIGIL}" ${args}
  WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
list(JOIN args " " shown)
set(report "command: vigil ${shown}\nexit code: ${rc}\n--- stdout\n${out}--- stderr\n${err}")

if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "expected exit code ${EXPECT_RC}\n${report}")
endif()
foreach(stream stderr stdout)
  string(TOUPPER "${stream}" upper)
  if(stream STREQUAL "stderr")
    set(content "${err}")
  else()
    set(content "${out}")
  endif()
  if(DEFINED EXPECT_${upper})
    string(REPLACE "|" ";" wanted "${EXPECT_${upper}}")
    foreach(w IN LISTS wanted)
      string(FIND "${content}" "${w}" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "${stream} does not contain '${w}'\n${report}")
      endif()
    endforeach()
  endif()
endforeach()
if(ABSENT AND EXISTS "${WORK_DIR}/${ABSENT}")
  message(FATAL_ERROR "${ABSENT} exists but must not\n${report}")
endif()
if(DEFINED PRESENT)
  string(REPLACE "|" ";" present "${PRESENT}")
  foreach(p IN LISTS present)
    if(NOT EXISTS "${WORK_DIR}/${p}")
      message(FATAL_ERROR "${p} was not written\n${report}")
    endif()
  endforeach()
endif()
message(STATUS "ok: vigil ${shown} -> ${rc}")
