find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary: every tests/{unit,property,scenario}/test_*.cpp is one unit's test file.
file(GLOB VIGIL_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/property/test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario/test_*.cpp)
add_executable(vigil_tests ${VIGIL_TEST_SOURCES})
target_include_directories(vigil_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vigil_tests PRIVATE vigil::vigil GTest::gtest_main vigil_build_flags)
# test_replay.cpp parses the replay page's embedded JSON back.
target_link_libraries(vigil_tests PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(vigil_tests PRIVATE PkgConfig::CAIRO)  # test_plot_figures decodes PNGs
# Tests that read the repository's files (examples/scenarios) find them here.
target_compile_definitions(vigil_tests PRIVATE VIGIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(vigil_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The installed package must be usable by a consumer: install into a scratch prefix, then
# configure, build and run tests/install/consumer against it.
if(NOT VIGIL_SANITIZE)  # a sanitised static library needs sanitiser flags in every consumer
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DVIGIL_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install)
endif()

# ---- the command-line tool ---------------------------------------------------------------------
# Each test runs the built `vigil` once through tests/cli/run_cli.cmake (see its header for the
# variables). Bad input must exit 2, name the key on stderr and leave --out uncreated.
set(VIGIL_CLI_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli.cmake)
set(VIGIL_SCENARIO2 ${PROJECT_SOURCE_DIR}/examples/scenarios/scenario2.yaml)

function(vigil_cli_test name)
  add_test(NAME cli_${name}
    COMMAND ${CMAKE_COMMAND} -DVIGIL=$<TARGET_FILE:vigil_cli>
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/${name} ${ARGN} -P ${VIGIL_CLI_SCRIPT})
  set_tests_properties(cli_${name} PROPERTIES LABELS cli TIMEOUT 120)
endfunction()

# scenario2.yaml with the given edits (-DEDITn_FROM=…, -DEDITn_TO=…) must be refused.
function(vigil_cli_bad_scenario name expect_stderr)
  vigil_cli_test(${name} -DSCENARIO_BASE=${VIGIL_SCENARIO2} "-DARGS=run|scenario.yaml|--out|out"
    -DEXPECT_RC=2 "-DEXPECT_STDERR=scenario.yaml|${expect_stderr}" -DABSENT=out ${ARGN})
endfunction()

vigil_cli_bad_scenario(bad_unknown_key "uav.limits.speed_mx|did you mean 'speed_max'"
  "-DEDIT1_FROM=speed_max: 10" "-DEDIT1_TO=speed_mx: 10")
vigil_cli_bad_scenario(bad_missing_key "duration|missing"
  "-DEDIT1_FROM=duration: 120" "-DEDIT1_TO=# no duration")
vigil_cli_bad_scenario(bad_wrong_type "uav.limits.speed_max: expected a number, got 'fast'"
  "-DEDIT1_FROM=speed_max: 10" "-DEDIT1_TO=speed_max: fast")
vigil_cli_bad_scenario(bad_nan "duration|'.nan'"
  "-DEDIT1_FROM=duration: 120" "-DEDIT1_TO=duration: .nan")
vigil_cli_bad_scenario(bad_position_length "uav.initial[1].position|[x, y]"
  "-DEDIT1_FROM=[0, 25]" "-DEDIT1_TO=[0, 25, 1]")
vigil_cli_bad_scenario(bad_yaml_syntax "YAML syntax error"
  "-DEDIT1_FROM=commands:" "-DEDIT1_TO=commands: [")
vigil_cli_bad_scenario(bad_speed_range "uav.limits.speed_m|12"
  "-DEDIT1_FROM=speed_min: 1" "-DEDIT1_TO=speed_min: 12")
vigil_cli_bad_scenario(bad_negative_radius "monitoring.no_fly_radius|-5"
  "-DEDIT1_FROM=no_fly_radius: 5" "-DEDIT1_TO=no_fly_radius: -5")
vigil_cli_bad_scenario(bad_unreachable_schedule "first_start"
  "-DEDIT1_FROM=first_start: 30" "-DEDIT1_TO=first_start: 1"
  "-DEDIT2_FROM=[0, 0]" "-DEDIT2_TO=[-300, 0]"
  "-DEDIT3_FROM=[0, 25]" "-DEDIT3_TO=[-300, 25]"
  "-DEDIT4_FROM=[0, 50]" "-DEDIT4_TO=[-300, 50]")
vigil_cli_test(bad_unreadable_file "-DARGS=run|missing.yaml|--out|out" -DEXPECT_RC=2
  "-DEXPECT_STDERR=missing.yaml|cannot read" -DABSENT=out)
vigil_cli_test(bad_out_is_a_file -DSCENARIO_BASE=${VIGIL_SCENARIO2}
  "-DARGS=run|scenario.yaml|--out|scenario.yaml/out" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--out|not a directory" -DABSENT=scenario.yaml/out)
vigil_cli_test(bad_missing_out "-DARGS=run|scenario.yaml" -DEXPECT_RC=2 "-DEXPECT_STDERR=--out")
vigil_cli_test(bad_check_not_json -DSCENARIO_BASE=${VIGIL_SCENARIO2} "-DARGS=check|scenario.yaml"
  -DEXPECT_RC=2 "-DEXPECT_STDERR=scenario.yaml: not valid JSON")
vigil_cli_test(bad_check_missing "-DARGS=check|none/mission.json" -DEXPECT_RC=2
  "-DEXPECT_STDERR=none/mission.json")

# The fault-injection example runs to the end and every flown piece certifies (exit 0).
vigil_cli_test(faults_example
  "-DARGS=run|${PROJECT_SOURCE_DIR}/examples/scenarios/faults.yaml|--out|out" -DEXPECT_RC=0
  "-DEXPECT_STDOUT=faults / conflicts|all flown pieces certified     yes")
vigil_cli_test(help "-DARGS=--help" -DEXPECT_RC=0 "-DEXPECT_STDOUT=run|check|--version|Exit codes")
vigil_cli_test(run_help "-DARGS=run|--help" -DEXPECT_RC=0
  "-DEXPECT_STDOUT=SCENARIO.yaml|--out|--quiet|--reproducible|--at|--no-figures|--no-replay")
vigil_cli_test(check_help "-DARGS=check|--help" -DEXPECT_RC=0 "-DEXPECT_STDOUT=mission.json")
vigil_cli_test(version "-DARGS=--version" -DEXPECT_RC=0 "-DEXPECT_STDOUT=vigil 0.1.0")

# The paper's Scenario 2 end to end: run, then check what it wrote.
vigil_cli_test(run_scenario2 "-DARGS=run|${VIGIL_SCENARIO2}|--out|out" -DEXPECT_RC=0
  "-DEXPECT_STDOUT=coverage|min separation|replay.html|wrote figures"
  "-DPRESENT=out/mission.json|out/samples.csv|out/replay.html|out/map.png|out/map.svg|out/map.pdf|out/histories.png|out/histories.svg|out/histories.pdf")
set_tests_properties(cli_run_scenario2 PROPERTIES FIXTURES_SETUP vigil_scenario2_run TIMEOUT 600)
vigil_cli_test(run_no_replay "-DARGS=run|${VIGIL_SCENARIO2}|--out|out|--no-replay" -DEXPECT_RC=0
  "-DPRESENT=out/mission.json|out/samples.csv" -DABSENT=out/replay.html)
vigil_cli_test(check_scenario2
  "-DARGS=check|${CMAKE_CURRENT_BINARY_DIR}/cli/run_scenario2/out/mission.json" -DEXPECT_RC=0
  "-DEXPECT_STDOUT=pieces checked|holds")
set_tests_properties(cli_check_scenario2 PROPERTIES FIXTURES_REQUIRED vigil_scenario2_run
  TIMEOUT 600)
# A mission.json whose scenario was edited to a lower turn-rate limit than the flown pieces reach:
# check must fail with a line per failing piece and exit 1.
vigil_cli_test(check_fails
  -DSCENARIO_BASE=${CMAKE_CURRENT_BINARY_DIR}/cli/run_scenario2/out/mission.json
  -DINPUT_NAME=mission.json "-DEDIT1_FROM=\"turn_rate_max\": 0.6" "-DEDIT1_TO=\"turn_rate_max\": 0.3"
  "-DARGS=check|mission.json" -DEXPECT_RC=1 "-DEXPECT_STDOUT=FAIL uav|turn_rate|audit")
set_tests_properties(cli_check_fails PROPERTIES FIXTURES_REQUIRED vigil_scenario2_run)
add_test(NAME cli_reproducible
  COMMAND ${CMAKE_COMMAND} -DVIGIL=$<TARGET_FILE:vigil_cli>
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/reproducible -DSCENARIO=${VIGIL_SCENARIO2}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/reproducible.cmake)
set_tests_properties(cli_reproducible PROPERTIES LABELS cli TIMEOUT 1200)

# ---- the replay page in a real browser ---------------------------------------------------------
# Flies scenario 2, opens DIR/replay.html in headless Chromium (Debian's, driven by playwright-core
# from web/node_modules), goes to given times through the URL and the page's controls and compares
# what the page reports with DIR/samples.csv; screenshots in build/tests/browser/replay/shots.
# Fails (never skips) when node, Chromium or playwright-core is missing. Not in the sanitizer
# build: it tests the page's JavaScript, which is the same bytes there, while the C++ that writes
# the page (replay::html) runs under the sanitizers in test_replay.cpp and cli_run_scenario2.
if(NOT VIGIL_SANITIZE)
  add_test(NAME browser_replay
    COMMAND ${CMAKE_COMMAND} -DVIGIL=$<TARGET_FILE:vigil_cli>
      -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_test.js
      -DNODE_MODULES=${PROJECT_SOURCE_DIR}/web/node_modules -DSCENARIO=${VIGIL_SCENARIO2}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/browser/replay
      -P ${CMAKE_CURRENT_SOURCE_DIR}/browser/run_browser.cmake)
  set_tests_properties(browser_replay PROPERTIES LABELS browser TIMEOUT 300)
endif()
# ---- figures: vigil render, and the figure options of vigil run --------------------------------
set(VIGIL_SCENARIO2_MISSION ${CMAKE_CURRENT_BINARY_DIR}/cli/run_scenario2/out/mission.json)
function(vigil_cli_render_test name)
  vigil_cli_test(${name} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES FIXTURES_REQUIRED vigil_scenario2_run)
endfunction()
vigil_cli_render_test(render_scenario2
  "-DARGS=render|${VIGIL_SCENARIO2_MISSION}|--out|figs|--at|2|--at|50,60|--format|png,svg"
  -DEXPECT_RC=0 "-DEXPECT_STDOUT=wrote|map_t050.png"
  "-DPRESENT=figs/map.png|figs/map.svg|figs/map_t002.png|figs/map_t050.svg|figs/map_t060.png|figs/histories.png|figs/histories.svg"
  -DABSENT=figs/map.pdf)
vigil_cli_render_test(render_bad_at "-DARGS=render|${VIGIL_SCENARIO2_MISSION}|--out|figs|--at|130"
  -DEXPECT_RC=2 "-DEXPECT_STDERR=--at 130|[0, 120] s" -DABSENT=figs)
vigil_cli_render_test(render_bad_at_negative
  "-DARGS=render|${VIGIL_SCENARIO2_MISSION}|--out|figs|--at|-1" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--at -1|[0, 120] s" -DABSENT=figs)
vigil_cli_render_test(render_bad_at_value
  "-DARGS=render|${VIGIL_SCENARIO2_MISSION}|--out|figs|--at|soon" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--at|soon" -DABSENT=figs)
vigil_cli_render_test(render_bad_format
  "-DARGS=render|${VIGIL_SCENARIO2_MISSION}|--out|figs|--format|png,gif" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--format|'gif'|png, svg, pdf" -DABSENT=figs)
vigil_cli_render_test(render_out_is_a_file
  -DSCENARIO_BASE=${VIGIL_SCENARIO2} "-DARGS=render|${VIGIL_SCENARIO2_MISSION}|--out|scenario.yaml"
  -DEXPECT_RC=2 "-DEXPECT_STDERR=--out|not a directory")
vigil_cli_test(render_bad_json -DSCENARIO_BASE=${VIGIL_SCENARIO2} "-DARGS=render|scenario.yaml"
  -DEXPECT_RC=2 "-DEXPECT_STDERR=scenario.yaml: not valid JSON" -DABSENT=map.png)
vigil_cli_test(render_missing "-DARGS=render|none/mission.json|--out|figs" -DEXPECT_RC=2
  "-DEXPECT_STDERR=none/mission.json|cannot read" -DABSENT=figs)
vigil_cli_test(render_help "-DARGS=render|--help" -DEXPECT_RC=0
  "-DEXPECT_STDOUT=mission.json|--out|--at|--format")
vigil_cli_test(run_bad_at "-DARGS=run|${VIGIL_SCENARIO2}|--out|out|--at|121" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--at 121|[0, 120] s" -DABSENT=out)
vigil_cli_test(run_no_figures "-DARGS=run|${VIGIL_SCENARIO2}|--out|out|--no-figures|--quiet"
  -DEXPECT_RC=0 -DPRESENT=out/mission.json -DABSENT=out/map.png)
# ---- campaigns: vigil campaign, --resume, --seed, SIGINT ---------------------------------------
set(VIGIL_CLI_CAMPAIGN ${CMAKE_CURRENT_SOURCE_DIR}/cli/campaign.yaml)
vigil_cli_test(campaign "-DARGS=campaign|${VIGIL_CLI_CAMPAIGN}|--seeds|1:3|--jobs|2|--out|c.jsonl"
  -DEXPECT_RC=0 "-DEXPECT_STDOUT=3 missions|coverage 1.0|worst certified margins|vigil run"
  "-DPRESENT=c.jsonl|c.jsonl.summary.json")
vigil_cli_test(campaign_bad_seeds
  "-DARGS=campaign|${VIGIL_CLI_CAMPAIGN}|--seeds|5:2|--out|c.jsonl" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--seeds|'5:2'|0 <= A <= B" -DABSENT=c.jsonl)
vigil_cli_test(campaign_bad_seeds_text
  "-DARGS=campaign|${VIGIL_CLI_CAMPAIGN}|--seeds|-1:x|--out|c.jsonl" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--seeds|'-1:x'|A:B" -DABSENT=c.jsonl)
vigil_cli_test(campaign_bad_jobs
  "-DARGS=campaign|${VIGIL_CLI_CAMPAIGN}|--seeds|1:2|--jobs|0|--out|c.jsonl" -DEXPECT_RC=2
  "-DEXPECT_STDERR=--jobs|0|[1, 256]" -DABSENT=c.jsonl)
vigil_cli_test(campaign_bad_variations -DSCENARIO_BASE=${VIGIL_CLI_CAMPAIGN}
  "-DARGS=campaign|scenario.yaml|--seeds|1:2|--out|c.jsonl" -DEXPECT_RC=2
  "-DEXPECT_STDERR=scenario.yaml:15:17: variations.start_jitter = -5 m|>= 0" -DABSENT=c.jsonl
  "-DEDIT1_FROM=start_jitter: 5" "-DEDIT1_TO=start_jitter: -5")
vigil_cli_test(run_seed "-DARGS=run|${VIGIL_CLI_CAMPAIGN}|--seed|3|--out|out" -DEXPECT_RC=0
  "-DEXPECT_STDOUT=(seed 3)|coverage" "-DPRESENT=out/mission.json")
add_test(NAME cli_campaign_resume
  COMMAND ${CMAKE_COMMAND} -DVIGIL=$<TARGET_FILE:vigil_cli>
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/campaign_resume -DSCENARIO=${VIGIL_CLI_CAMPAIGN}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/campaign_resume.cmake)
set_tests_properties(cli_campaign_resume PROPERTIES LABELS cli TIMEOUT 600)
add_executable(vigil_sigint_test cli/sigint_test.cpp)
target_link_libraries(vigil_sigint_test PRIVATE vigil::vigil vigil_build_flags)
add_test(NAME cli_sigint
  COMMAND vigil_sigint_test $<TARGET_FILE:vigil_cli> ${VIGIL_SCENARIO2} ${VIGIL_CLI_CAMPAIGN}
    ${CMAKE_CURRENT_BINARY_DIR}/cli/sigint)
set_tests_properties(cli_sigint PROPERTIES LABELS cli TIMEOUT 900)
