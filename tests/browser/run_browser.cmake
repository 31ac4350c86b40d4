# Runs tests/browser/replay_test.js (ctest: tests/CMakeLists.txt, label `browser`). Fails, with the
# way to fix it, when node, Chromium or playwright-core is missing: CI installs them through
# scripts/install-deps.sh, so a missing one is an error, never a skip.
#   VIGIL         the vigil binary
#   SCRIPT        tests/browser/replay_test.js
#   NODE_MODULES  web/node_modules (playwright-core)
#   SCENARIO      the scenario file to fly
#   WORK_DIR      scratch directory (emptied first): the mission, screenshots
cmake_minimum_required(VERSION 3.25)

set(fix "run scripts/install-deps.sh (it installs Debian's chromium, node and npm, and runs 'npm ci' in web/)")
find_program(NODE NAMES node nodejs)
if(NOT NODE)
  message(FATAL_ERROR "browser test: node not found on PATH; ${fix}")
endif()
if(DEFINED ENV{VIGIL_CHROMIUM})
  set(CHROMIUM "$ENV{VIGIL_CHROMIUM}")
else()
  find_program(CHROMIUM NAMES chromium chromium-browser)
endif()
if(NOT CHROMIUM OR NOT EXISTS "${CHROMIUM}")
  message(FATAL_ERROR "browser test: Chromium not found (looked for 'chromium' on PATH and "
    "$VIGIL_CHROMIUM); ${fix}")
endif()
if(NOT EXISTS "${NODE_MODULES}/playwright-core/package.json")
  message(FATAL_ERROR "browser test: ${NODE_MODULES}/playwright-core is missing; ${fix}")
endif()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(
  COMMAND "${NODE}" "${SCRIPT}" --vigil "${VIGIL}" --scenario "${SCENARIO}" --work "${WORK_DIR}"
    --chromium "${CHROMIUM}" --node-modules "${NODE_MODULES}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "browser test failed (exit ${rc}); screenshots in ${WORK_DIR}/shots")
endif()
