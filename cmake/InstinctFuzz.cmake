# Fuzz harnesses (planner/fuzz, cli/fuzz). Each harness is one
# LLVMFuzzerTestOneInput, built twice:
# - always, with planner/fuzz/replay_main.cpp, as <name>_replay: the ordinary
#   test suite (and its ASan build) replays the harness's regression corpus
#   (<folder>/regressions/<name>) and seed files through it (label fuzz-replay);
# - with INSTINCT_FUZZ=ON (clang), as <name>_fuzz, a libFuzzer binary with
#   ASan and UBSan; ctest -L fuzz runs it for a fixed number of executions
#   from a fixed seed over its seed corpus (deterministic). For a long
#   campaign: -DINSTINCT_FUZZ_RUNS=-1 -DINSTINCT_FUZZ_SECONDS=3600 runs each
#   harness for an hour instead (not deterministic then: time-bounded).
set(INSTINCT_FUZZ_RUNS "" CACHE STRING "Executions per harness in ctest -L fuzz (empty: each harness's default; -1: no limit)")
set(INSTINCT_FUZZ_SECONDS "" CACHE STRING "Seconds per harness in ctest -L fuzz (empty: no time limit)")
set(INSTINCT_FUZZ_DIR ${PROJECT_SOURCE_DIR}/planner/fuzz)
if(INSTINCT_FUZZ AND NOT TARGET fuzzers)
  add_custom_target(fuzzers)
endif()

# instinct_fuzz_harness(<name> SOURCE <file> LIBS <libs...> SEEDS <files or folders...>
#                       [DICT <file>] [RUNS <n>] [MAX_LEN <bytes>] [SETUP <fixture>])
function(instinct_fuzz_harness name)
  cmake_parse_arguments(F "" "SOURCE;DICT;RUNS;SETUP;MAX_LEN" "LIBS;SEEDS" ${ARGN})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set(seeds)
  if(EXISTS ${regressions})
    list(APPEND seeds ${regressions})
  endif()
  foreach(s IN LISTS F_SEEDS)
    if(EXISTS ${s} OR s MATCHES "^${CMAKE_BINARY_DIR}")
      list(APPEND seeds ${s})
    endif()
  endforeach()

  add_executable(${name}_replay ${F_SOURCE} ${INSTINCT_FUZZ_DIR}/replay_main.cpp)
  target_include_directories(${name}_replay PRIVATE ${INSTINCT_FUZZ_DIR})
  target_link_libraries(${name}_replay PRIVATE ${F_LIBS})
  instinct_warnings(${name}_replay)
  add_test(NAME fuzz_replay.${name} COMMAND ${name}_replay ${seeds})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz-replay)
  if(F_SETUP)
    set_tests_properties(fuzz_replay.${name} PROPERTIES FIXTURES_REQUIRED ${F_SETUP})
  endif()

  if(INSTINCT_FUZZ)
    add_executable(${name}_fuzz ${F_SOURCE})
    target_include_directories(${name}_fuzz PRIVATE ${INSTINCT_FUZZ_DIR})
    target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers ${name}_fuzz)
    set(runs ${F_RUNS})
    if(INSTINCT_FUZZ_RUNS)
      set(runs ${INSTINCT_FUZZ_RUNS})
    endif()
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${name}_fuzz> -DNAME=${name}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz-${name} -DRUNS=${runs} -DSECONDS=${INSTINCT_FUZZ_SECONDS} -DDICT=${F_DICT} -DMAX_LEN=${F_MAX_LEN}
                     "-DSEEDS=${seeds}" -DREGRESSIONS=${regressions}
                     -P ${PROJECT_SOURCE_DIR}/cmake/run_fuzzer.cmake)
    set(timeout 1800)
    if(INSTINCT_FUZZ_SECONDS)
      math(EXPR timeout "${INSTINCT_FUZZ_SECONDS} + 600")
    endif()
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
    if(F_SETUP)
      set_tests_properties(fuzz.${name} PROPERTIES FIXTURES_REQUIRED ${F_SETUP})
    endif()
  endif()
endfunction()
