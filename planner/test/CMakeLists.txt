# One test executable for the SPEC rules, named after SPEC sections.
file(GLOB core_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT core_tests)
  return()  # no test files yet
endif()
add_executable(core_tests ${core_tests})
target_link_libraries(core_tests PRIVATE instinct_host GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE INSTINCT_SHARED_PLANS="${INSTINCT_SHARED_PLANS}"
                                              INSTINCT_PLANS="${PROJECT_SOURCE_DIR}/plans")
instinct_warnings(core_tests)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# The core must build as freestanding C++14 too (what avr-g++ 5.4 gets), as
# it is and with each of its switches off (config.h), as the firmware may
# build it: a switch combination that does not compile fails here, not on a
# robot.
function(core_cxx14_check name)
  add_library(${name} OBJECT cxx14_check.cc)
  target_link_libraries(${name} PRIVATE instinct_core)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 14)
  target_compile_definitions(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -ffreestanding -fno-exceptions -fno-rtti -Wpedantic)
  instinct_warnings(${name})
endfunction()
core_cxx14_check(core_cxx14_check)
core_cxx14_check(core_cxx14_check_no_counters INSTINCT_COUNTERS=0)
core_cxx14_check(core_cxx14_check_no_monitor INSTINCT_MONITOR=0)
core_cxx14_check(core_cxx14_check_no_counters_monitor INSTINCT_COUNTERS=0 INSTINCT_MONITOR=0)
