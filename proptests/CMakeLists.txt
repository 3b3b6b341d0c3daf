# Property-based tests (RapidCheck): random well-formed plans and scenarios
# run on the core, checked rule by rule (core_properties_test.cpp), against
# the reference model (differential_test.cpp, once model/ builds), and the
# text command interpreter against a model of the plan store
# (commands_state_test.cpp). See README.md for the budget and failure files.
find_package(rapidcheck CONFIG QUIET)
if(NOT rapidcheck_FOUND)
  message(STATUS "proptests: RapidCheck not found (Debian librapidcheck-dev): the property tests are skipped")
  return()
endif()

# Case counts, in percent of each property's default (README.md). Sanitizer
# builds run 3 % of them by default: they are ~35x slower.
set(INSTINCT_PROPTEST_PERCENT "" CACHE STRING
    "Percent of the property tests' default case counts (empty: 100, or 3 with INSTINCT_SANITIZE)")
if(INSTINCT_PROPTEST_PERCENT STREQUAL "")
  if(INSTINCT_SANITIZE)
    set(proptest_percent 3)
  else()
    set(proptest_percent 100)
  endif()
else()
  set(proptest_percent ${INSTINCT_PROPTEST_PERCENT})
endif()
set(proptest_failures "${CMAKE_BINARY_DIR}/proptests-failures")

add_library(instinct_propsupport STATIC
  gen/plan_gen.cpp
  gen/scenario_gen.cpp
  support/observe.cpp
  support/prop.cpp
  support/harness.cpp)
target_include_directories(instinct_propsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(instinct_propsupport PUBLIC instinct_host rapidcheck GTest::gtest)
target_compile_definitions(instinct_propsupport PRIVATE
  INSTINCT_PROPTEST_PERCENT=${proptest_percent}
  INSTINCT_PROPTEST_FAILURES="${proptest_failures}"
  INSTINCT_EXE_PATH="$<TARGET_FILE:instinct>")
instinct_warnings(instinct_propsupport)

set(proptest_sources core_properties_test.cpp commands_state_test.cpp plan_file_test.cpp shrinking_test.cpp)
if(TARGET instinct_model)
  list(APPEND proptest_sources differential_test.cpp)
else()
  message(STATUS "proptests: no instinct_model target yet: the differential property is not built")
endif()
add_executable(proptests ${proptest_sources})
target_link_libraries(proptests PRIVATE instinct_propsupport GTest::gtest_main)
if(TARGET instinct_model)
  target_link_libraries(proptests PRIVATE instinct_model)
endif()
add_dependencies(proptests instinct)
instinct_warnings(proptests)
gtest_discover_tests(proptests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS proptests TIMEOUT 900)

# The AVR property (avr_differential_test.cpp): the bench firmware in simavr
# against the host core on generated plans. Needs the simavr harness; the
# firmware is built by firmware/ (ExternalProject), after this directory, so
# the dependency is added there, and the test skips when the ELFs are absent.
if(TARGET instinct_avr_harness)
  add_executable(proptests_avr avr_differential_test.cpp)
  target_link_libraries(proptests_avr PRIVATE instinct_propsupport instinct_avr_harness GTest::gtest_main)
  target_compile_definitions(proptests_avr PRIVATE INSTINCT_FIRMWARE_DIR="${CMAKE_BINARY_DIR}/firmware/avr")
  instinct_warnings(proptests_avr)
  gtest_discover_tests(proptests_avr DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "proptests;firmware" TIMEOUT 900)
else()
  message(STATUS "proptests: no simavr harness: the AVR property is not built")
endif()

# The mutation check (mutation/, label `mutation`, not in the default run).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mutation/CMakeLists.txt)
  add_subdirectory(mutation)
endif()
