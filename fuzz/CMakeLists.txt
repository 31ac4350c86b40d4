# libFuzzer targets (clang only): -DVIGIL_BUILD_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++.
# The library is built with -fsanitize=fuzzer-no-link,address,undefined (coverage feedback from
# vigil's own code); each target links libFuzzer's main. fuzz/README.md: commands and corpus.
# `make asan` is such a build: with the tests on, each target also has a short deterministic run
# over the committed corpus as a ctest test (label fuzz), so CI fuzzes every change.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VIGIL_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()
# Inputs of the ctest runs (about 10 s each in the sanitizer build on one core) and their limits.
set(VIGIL_FUZZ_TEST_RUNS_scenario 30000)
set(VIGIL_FUZZ_TEST_RUNS_mission 60000)
set(VIGIL_FUZZ_MAX_LEN_scenario 4096)
set(VIGIL_FUZZ_MAX_LEN_mission 32768)
foreach(name scenario mission)
  add_executable(vigil_fuzz_${name} fuzz_${name}.cpp asan_options.cpp)
  target_link_libraries(vigil_fuzz_${name} PRIVATE vigil::vigil vigil_build_flags)
  target_compile_options(vigil_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(vigil_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  if(VIGIL_BUILD_TESTS)
    add_test(NAME fuzz_${name}
      COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:vigil_fuzz_${name}>
        -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/run-${name} -DRUNS=${VIGIL_FUZZ_TEST_RUNS_${name}}
        -DMAX_LEN=${VIGIL_FUZZ_MAX_LEN_${name}} -DSEED=1
        -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
