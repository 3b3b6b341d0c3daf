# instinct_report's tests: the logic (report_tests, everywhere) and the
# release gate itself (label gate, where the AVR firmware and the simavr
# harness are built).
add_executable(report_tests report_test.cpp)
target_link_libraries(report_tests PRIVATE instinct_report_lib GTest::gtest_main)
instinct_warnings(report_tests)
gtest_discover_tests(report_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX report.)

set(expect ${CMAKE_CURRENT_SOURCE_DIR}/run_expect.cmake)
set(budget ${PROJECT_SOURCE_DIR}/reports/budget.json)
set(here ${CMAKE_CURRENT_BINARY_DIR})

# Bad input: a clear error naming the file and the field, exit status 2.
file(WRITE ${here}/bad-budget.json
     "{\"schema\": \"instinct-budget/1\", \"entries\": [{\"plan\": \"plans/latching.inst\", "
     "\"scenarios\": [\"plans/latching.scenario\"], \"target\": \"atmega2560\", \"engine\": \"core\", "
     "\"ids\": 8, \"budget\": {\"stack_bytes\": \"lots\"}}]}\n")
add_test(NAME report.gate_bad_budget
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:instinct_report>|gate|--budget|${here}/bad-budget.json|--figures|${here}/none.json"
                 -DEXPECT_STATUS=2
                 "-DEXPECT_OUTPUT=bad-budget.json: field 'entries\\[0\\].budget.stack_bytes': expected a number"
                 -P ${expect})
add_test(NAME report.gate_missing_figures
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:instinct_report>|gate|--budget|${budget}|--figures|${here}/none.json"
                 -DEXPECT_STATUS=2 "-DEXPECT_OUTPUT=none.json: cannot be read" -P ${expect})

if(NOT TARGET firmware_avr OR NOT TARGET instinct_avr_harness)
  message(STATUS "reports: no AVR firmware or simavr harness: the release gate (ctest -L gate) is not registered")
  return()
endif()

# The gate: `instinct bench` on every budget entry, compared with the
# checked-in budget. Its figures are kept for the tests after it.
add_test(NAME gate.budget
         COMMAND instinct_report gate --budget ${budget} --instinct $<TARGET_FILE:instinct>
                 --root ${PROJECT_SOURCE_DIR} --shared ${INSTINCT_SHARED_PLANS} --save-figures ${here}/gate-figures.json)
set_tests_properties(gate.budget PROPERTIES LABELS gate FIXTURES_SETUP gate_figures TIMEOUT 120)

# The same figures against a budget 10% under them: the gate must fail and
# say which figure, its budget and its value.
add_test(NAME gate.fails_on_lowered_budget
         COMMAND ${CMAKE_COMMAND}
                 "-DBEFORE=$<TARGET_FILE:instinct_report>|budget|--budget|${budget}|--figures|${here}/gate-figures.json|--margin|-10|--out|${here}/lowered-budget.json"
                 "-DCOMMAND=$<TARGET_FILE:instinct_report>|gate|--budget|${here}/lowered-budget.json|--figures|${here}/gate-figures.json"
                 -DEXPECT_STATUS=1
                 "-DEXPECT_OUTPUT=gate: FAILED: [0-9]+ figures over .*lowered-budget.json \\(figure, budget, value\\);atmega2560 core ids8: net_cycles_median, budget [0-9]+, value [0-9]+ \\(\\+[0-9.]+%\\);stack_bytes, budget [0-9]+, value [0-9]+"
                 -P ${expect})
set_tests_properties(gate.fails_on_lowered_budget PROPERTIES LABELS gate FIXTURES_REQUIRED gate_figures)

# And the real budget passes on them (what gate.budget decided, from the
# saved figures, so that it does not hang on a second measurement).
add_test(NAME gate.passes_on_budget
         COMMAND ${CMAKE_COMMAND}
                 "-DCOMMAND=$<TARGET_FILE:instinct_report>|gate|--budget|${budget}|--figures|${here}/gate-figures.json"
                 -DEXPECT_STATUS=0 "-DEXPECT_OUTPUT=gate: PASSED: [0-9]+ figures of [0-9]+ runs within" -P ${expect})
set_tests_properties(gate.passes_on_budget PROPERTIES LABELS gate FIXTURES_REQUIRED gate_figures)
