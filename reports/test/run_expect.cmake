# Runs a command and checks its exit status and output (stdout + stderr):
#   cmake -DCOMMAND="a|b|c" -DEXPECT_STATUS=N -DEXPECT_OUTPUT="regex;regex" [-DBEFORE="x|y"] -P run_expect.cmake
# BEFORE, when given, runs first and must succeed (it prepares an input).
# Arguments are separated by | so that they pass through -D unchanged.
cmake_policy(SET CMP0054 NEW)  # quoted arguments are strings: `step STREQUAL "BEFORE"` compares names
foreach(step BEFORE COMMAND)
  if(NOT DEFINED ${step})
    continue()
  endif()
  string(REPLACE "|" ";" argv "${${step}}")
  execute_process(COMMAND ${argv} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${step}: ${${step}}\nstatus ${status}\n${out}${err}")
  if(step STREQUAL "BEFORE" AND NOT status EQUAL 0)
    message(FATAL_ERROR "the preparing command failed")
  endif()
endforeach()
if(NOT status EQUAL EXPECT_STATUS)
  message(FATAL_ERROR "expected exit status ${EXPECT_STATUS}, got ${status}")
endif()
foreach(re IN LISTS EXPECT_OUTPUT)
  if(NOT "${out}${err}" MATCHES "${re}")
    message(FATAL_ERROR "the output does not match: ${re}")
  endif()
endforeach()
