# The mutation check: each mutant of mutants.ini breaks one SPEC rule in a
# copy of the core; the property suite must fail on every one. It rebuilds
# the suite once per mutant, so it is kept out of the default test run
# (.ci/test runs `ctest -LE mutation`); run it with `ctest -L mutation`.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  message(STATUS "mutation check: no python3, not registered")
  return()
endif()
add_test(NAME mutation.proptests
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutate.py
                 --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_BINARY_DIR}/mutation
                 --report ${CMAKE_BINARY_DIR}/mutation/REPORT.md)
set_tests_properties(mutation.proptests PROPERTIES LABELS mutation TIMEOUT 14400)
