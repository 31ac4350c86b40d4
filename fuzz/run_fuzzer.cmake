# One short, deterministic libFuzzer run (a ctest test of the sanitizer build, fuzz/CMakeLists.txt):
# the committed corpus, a fixed seed, a fixed number of inputs, no address-space randomisation. New inputs go to a scratch
# directory emptied first (so every run is the same), never into the committed corpus; a crash,
# a sanitizer report, a leak, a timeout or an unclear message fails the test, and the input that
# did it is left in WORK_DIR.
#   cmake -DFUZZER=… -DCORPUS=… -DWORK_DIR=… -DRUNS=… -DMAX_LEN=… -DSEED=… -P run_fuzzer.cmake
foreach(v FUZZER CORPUS WORK_DIR RUNS MAX_LEN SEED)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_fuzzer.cmake: -D${v}=… is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/new)
# With a fixed seed libFuzzer still mutates with values its comparison hooks saw, some of them
# addresses: without address-space randomisation (setarch -R, util-linux) two runs are the same.
find_program(SETARCH setarch)
set(no_aslr)
if(SETARCH)
  set(no_aslr ${SETARCH} -R)
endif()
execute_process(
  COMMAND ${no_aslr} ${FUZZER} -runs=${RUNS} -seed=${SEED} -max_len=${MAX_LEN} -timeout=10
    -rss_limit_mb=2048 -reload=0 -print_final_stats=1 -artifact_prefix=${WORK_DIR}/
    ${WORK_DIR}/new ${CORPUS}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
file(WRITE ${WORK_DIR}/fuzz.log "${out}")
string(REGEX MATCHALL "stat::[a-z_]+: +[0-9]+" stats "${out}")
string(REGEX MATCH "#[0-9]+[ \t]+DONE[^\n]*" done "${out}")
list(JOIN stats "; " stats)
message("${done}\n${stats}")
if(NOT rc EQUAL 0)
  string(LENGTH "${out}" n)
  if(n GREATER 6000)
    math(EXPR from "${n} - 6000")
    string(SUBSTRING "${out}" ${from} 6000 out)
  endif()
  message(FATAL_ERROR "${FUZZER} exited with ${rc} (log: ${WORK_DIR}/fuzz.log):\n${out}")
endif()
