# libFuzzer targets (clang only): -DVIGIL_BUILD_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++.
# The library is built with -fsanitize=fuzzer-no-link,address,undefined (coverage feedback from
# vigil's own code); each target links libFuzzer's main. fuzz/README.md: commands and corpus.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VIGIL_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(name scenario mission)
  add_executable(vigil_fuzz_${name} fuzz_${name}.cpp asan_options.cpp)
  target_link_libraries(vigil_fuzz_${name} PRIVATE vigil::vigil vigil_build_flags)
  target_compile_options(vigil_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(vigil_fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
