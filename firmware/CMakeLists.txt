# The AVR firmware, from the host build ("AVR from day one").
#
# 1. make_firmware_data (a host tool, tools/) turns each program's plan and
#    scenario into a header: the plan's command lines and its binary image in
#    PROGMEM, the scenario as tables.
# 2. firmware/avr is configured with cmake/avr-gcc.cmake as an external project
#    and builds the core alone and the ELFs for each MCU (see avr/CMakeLists.txt),
#    printing avr-size of each.
# 3. Tests: firmware.size (avr-size of everything, and the core against a
#    budget) and firmware.simavr_trace_* (the harness, harness/, runs each ELF
#    in simavr and compares its UART output byte for byte with the trace of
#    `instinct run` on the same plan and scenario).
#
# Programs: `plan` is the R5 robot's Plan6 from the corpus when it is there,
# else the firmware's own plans/demo.inst; `demo` (plans/demo.inst) is built
# and checked too when `plan` is Plan6.
include(ExternalProject)

# The tools beside the avr-g++ the top level found.
get_filename_component(fw_avr_bin ${INSTINCT_AVR_GXX} DIRECTORY)
set(INSTINCT_AVR_PREFIX "${fw_avr_bin}/avr-")

set(INSTINCT_FW_MCUS "atmega2560;atmega328p" CACHE STRING "AVR parts the firmware is built for")
set(INSTINCT_FW_DEFINES_atmega2560 "" CACHE STRING
    "Core switches for the ATmega2560 build (e.g. INSTINCT_COUNTERS=0;INSTINCT_MONITOR=0)")
set(INSTINCT_FW_DEFINES_atmega328p "" CACHE STRING
    "Core switches for the ATmega328P build (e.g. INSTINCT_COUNTERS=0;INSTINCT_MONITOR=0)")
# The core alone was 13,971 bytes of text when the firmware was added (the
# 2016 planner: 6.0 KB plus 3.9 KB of avr-libc printf/scanf/malloc): over the
# 8 KB target, so the hard budget is 16 KB and firmware.size prints the
# distance to the target. -DINSTINCT_FW_CORE_BUDGET=8192 makes the target hard.
set(INSTINCT_FW_CORE_BUDGET 16384 CACHE STRING
    "Most bytes of text the core alone (core-<mcu>.a) may take; firmware.size fails above it")
set(INSTINCT_FW_CORE_TARGET 8192 CACHE STRING
    "Bytes of text the core alone should take; firmware.size reports how far it is from it")

# --- the programs: plan file and scenario -----------------------------------
set(fw_plan6 "${INSTINCT_SHARED_PLANS}/r5/Plan6.inst")
set(fw_demo_plan "${CMAKE_CURRENT_SOURCE_DIR}/plans/demo.inst")
set(fw_demo_scenario "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/demo.scn")
if(EXISTS ${fw_plan6})
  set(fw_programs plan demo)
  set(fw_plan_plan ${fw_plan6})
  set(fw_plan_scenario "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/plan6.scn")
  message(STATUS "firmware: plan-* run ${fw_plan6}")
else()
  set(fw_programs plan)
  set(fw_plan_plan ${fw_demo_plan})
  set(fw_plan_scenario ${fw_demo_scenario})
  message(STATUS "firmware: ${fw_plan6} not found; plan-* run the firmware's own plans/demo.inst")
endif()
set(fw_demo_plan_file ${fw_demo_plan})
set(fw_demo_scenario_file ${fw_demo_scenario})
set(fw_plan_plan_file ${fw_plan_plan})
set(fw_plan_scenario_file ${fw_plan_scenario})

# --- 1. the data headers ----------------------------------------------------
add_executable(make_firmware_data tools/make_firmware_data.cpp)
target_link_libraries(make_firmware_data PRIVATE instinct_host)
instinct_warnings(make_firmware_data)

set(fw_data_dir ${CMAKE_CURRENT_BINARY_DIR}/data)
file(MAKE_DIRECTORY ${fw_data_dir})
set(fw_stamps)
foreach(prog IN LISTS fw_programs)
  set(header ${fw_data_dir}/${prog}_data.h)
  set(stamp ${fw_data_dir}/${prog}_data.stamp)
  # The tool rewrites the header only when its contents change, so the
  # firmware is rebuilt only then; the stamp tells make the step ran.
  add_custom_command(OUTPUT ${stamp}
                     BYPRODUCTS ${header}
                     COMMAND make_firmware_data --plan ${fw_${prog}_plan_file}
                             --scenario ${fw_${prog}_scenario_file} --out ${header}
                     COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
                     DEPENDS make_firmware_data ${fw_${prog}_plan_file} ${fw_${prog}_scenario_file}
                     COMMENT "Generating the firmware data of '${prog}' from ${fw_${prog}_plan_file}"
                     VERBATIM)
  list(APPEND fw_stamps ${stamp})
endforeach()
add_custom_target(firmware_data DEPENDS ${fw_stamps})

# --- 2. the AVR build -------------------------------------------------------
set(fw_avr_dir ${CMAKE_CURRENT_BINARY_DIR}/avr)
string(REPLACE ";" "|" fw_programs_arg "${fw_programs}")
string(REPLACE ";" "|" fw_mcus_arg "${INSTINCT_FW_MCUS}")
set(fw_defines_args)
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  string(REPLACE ";" "|" defs "${INSTINCT_FW_DEFINES_${mcu}}")
  list(APPEND fw_defines_args "-DINSTINCT_FW_DEFINES_${mcu}=${defs}")
endforeach()
ExternalProject_Add(firmware_avr
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/avr
  BINARY_DIR ${fw_avr_dir}
  LIST_SEPARATOR |
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/avr-gcc.cmake
             -DAVR_TOOLCHAIN_PREFIX=${INSTINCT_AVR_PREFIX}
             -DCMAKE_BUILD_TYPE=MinSizeRel
             -DINSTINCT_CORE_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/planner/include
             -DINSTINCT_FW_DATA_DIR=${fw_data_dir}
             -DINSTINCT_FW_PROGRAMS=${fw_programs_arg}
             -DINSTINCT_FW_MCUS=${fw_mcus_arg}
             ${fw_defines_args}
  INSTALL_COMMAND ""
  # Always run the inner build: it knows its own dependencies (the core
  # headers, the sources, the data headers).
  BUILD_ALWAYS ON
  DEPENDS firmware_data
  USES_TERMINAL_BUILD ON)

# What the AVR build makes, for the tests: the event variants exist only
# where the monitor is compiled in (as in avr/CMakeLists.txt).
set(fw_files)
set(fw_core_files)
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  set(fw_variants_${mcu} ram image)
  if(NOT "INSTINCT_MONITOR=0" IN_LIST INSTINCT_FW_DEFINES_${mcu})
    list(APPEND fw_variants_${mcu} ram-events image-events)
  endif()
  list(APPEND fw_core_files ${fw_avr_dir}/core-${mcu}.a)
  list(APPEND fw_files ${fw_avr_dir}/core-${mcu}.a ${fw_avr_dir}/core-image-${mcu}.a)
  foreach(prog IN LISTS fw_programs)
    foreach(variant IN LISTS fw_variants_${mcu})
      list(APPEND fw_files ${fw_avr_dir}/${prog}-${variant}-${mcu}.elf)
    endforeach()
  endforeach()
endforeach()

# --- 3. the tests -----------------------------------------------------------
if(NOT BUILD_TESTING)
  return()
endif()

string(REPLACE ";" "|" fw_files_arg "${fw_files}")
string(REPLACE ";" "|" fw_core_files_arg "${fw_core_files}")
find_program(INSTINCT_AVR_SIZE ${INSTINCT_AVR_PREFIX}size REQUIRED)
add_test(NAME firmware.size
         COMMAND ${CMAKE_COMMAND} -DAVR_SIZE=${INSTINCT_AVR_SIZE} -DFILES=${fw_files_arg}
                 -DCORE_FILES=${fw_core_files_arg} -DBUDGET=${INSTINCT_FW_CORE_BUDGET}
                 -DTARGET=${INSTINCT_FW_CORE_TARGET}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_size.cmake)

# The harness needs libsimavr. Its pkg-config file requires libelf's, which
# not every system has (libelf-dev); then look for the library directly.
find_package(PkgConfig QUIET)
set(fw_simavr_found OFF)
if(PkgConfig_FOUND)
  pkg_check_modules(SIMAVR QUIET IMPORTED_TARGET simavr)
  if(SIMAVR_FOUND)
    set(fw_simavr_found ON)
    set(fw_simavr_target PkgConfig::SIMAVR)
  endif()
endif()
if(NOT fw_simavr_found)
  find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
  find_library(SIMAVR_LIBRARY simavr)
  if(SIMAVR_INCLUDE_DIR AND SIMAVR_LIBRARY)
    set(fw_simavr_found ON)
    add_library(fw_simavr INTERFACE)
    target_include_directories(fw_simavr SYSTEM INTERFACE ${SIMAVR_INCLUDE_DIR})
    target_link_libraries(fw_simavr INTERFACE ${SIMAVR_LIBRARY})
    set(fw_simavr_target fw_simavr)
    message(STATUS "firmware: pkg-config found no usable simavr (is libelf's .pc missing?); "
                   "using ${SIMAVR_LIBRARY} and ${SIMAVR_INCLUDE_DIR}")
  endif()
endif()
if(NOT fw_simavr_found)
  message(STATUS "firmware: simavr (libsimavr-dev) not found; the firmware is built but the "
                 "firmware.simavr_trace_* tests are not registered")
  return()
endif()

add_executable(simavr_trace harness/simavr_trace.cpp)
target_link_libraries(simavr_trace PRIVATE ${fw_simavr_target})
instinct_warnings(simavr_trace)

foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  foreach(prog IN LISTS fw_programs)
    foreach(variant IN LISTS fw_variants_${mcu})
      set(events)
      if(variant MATCHES "events")
        set(events --events)
      endif()
      string(REPLACE "-" "_" v "${variant}")
      set(name firmware.simavr_trace_${mcu}_${v})
      if(NOT prog STREQUAL "plan")
        set(name firmware.simavr_trace_${prog}_${mcu}_${v})
      endif()
      add_test(NAME ${name}
               COMMAND simavr_trace --mcu ${mcu} --elf ${fw_avr_dir}/${prog}-${variant}-${mcu}.elf
                       --instinct $<TARGET_FILE:instinct> --plan ${fw_${prog}_plan_file}
                       --scenario ${fw_${prog}_scenario_file} ${events}
                       --save ${CMAKE_CURRENT_BINARY_DIR}/traces/${prog}-${variant}-${mcu})
      set_tests_properties(${name} PROPERTIES TIMEOUT 300)
    endforeach()
  endforeach()
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/traces)
