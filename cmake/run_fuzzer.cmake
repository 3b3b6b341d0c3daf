# Runs one libFuzzer harness (see InstinctFuzz.cmake): a fixed number of
# executions from seed 1 over a fresh working corpus plus the seeds, so the
# run is the same every time. A crash leaves its input in WORK/artifacts,
# with the line to add it to the regression corpus.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
set(args -runs=${RUNS} -seed=1 -print_final_stats=1 -timeout=20 -rss_limit_mb=2048 -artifact_prefix=${WORK}/artifacts/)
if(SECONDS)
  list(APPEND args -max_total_time=${SECONDS})
endif()
if(MAX_LEN)
  list(APPEND args -max_len=${MAX_LEN})
endif()
if(DICT)
  list(APPEND args -dict=${DICT})
endif()
# libFuzzer reads corpus folders only: single seed files are copied into one.
set(dirs ${WORK}/corpus)
foreach(s IN LISTS SEEDS)
  if(IS_DIRECTORY ${s})
    list(APPEND dirs ${s})
  elseif(EXISTS ${s})
    file(COPY ${s} DESTINATION ${WORK}/seeds)
    list(APPEND dirs ${WORK}/seeds)
  endif()
endforeach()
list(REMOVE_DUPLICATES dirs)
execute_process(COMMAND ${EXE} ${args} ${dirs} RESULT_VARIABLE rc ERROR_VARIABLE log)
# The last lines: libFuzzer's "#N DONE cov: ... ft: ..." and its final stats.
string(REGEX MATCHALL "[^\n]*(DONE|stat::)[^\n]*" summary "${log}")
string(REPLACE ";" "\n" summary "${summary}")
message("${NAME}: ${summary}")
if(NOT rc EQUAL 0)
  file(GLOB found ${WORK}/artifacts/*)
  message(FATAL_ERROR "${log}\n${NAME}: the fuzzer failed (exit ${rc}); its input: ${found}\n"
                      "Add it to the regression corpus: cp <input> ${REGRESSIONS}/")
endif()
