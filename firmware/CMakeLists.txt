# The AVR firmware, from the host build ("AVR from day one").
#
# 1. firmware/avr is configured with cmake/avr-gcc.cmake as an external
#    project and builds the core alone (for its size) and, per MCU, ID width
#    and plan store, the bench firmware and its baseline (avr/CMakeLists.txt).
#    The bench firmware takes any plan and scenario over USART0.
# 2. `instinct bench` (cli/src/commands/bench.cpp) runs it in simavr through
#    the harness (harness/, linked into `instinct`): it sends the plan and the
#    scenario, times every call into the core from the marks the firmware
#    writes, and checks its trace against `instinct run`'s.
# 3. Tests: firmware.size (avr-size of everything, the core against a
#    budget) and firmware.bench_* (`instinct bench` on the bundled plans, its
#    JSON checked by bench_check: trace identity and sane figures).
include(ExternalProject)

# The tools beside the avr-g++ the top level found.
get_filename_component(fw_avr_bin ${INSTINCT_AVR_GXX} DIRECTORY)
set(INSTINCT_AVR_PREFIX "${fw_avr_bin}/avr-")

set(INSTINCT_FW_MCUS "atmega2560;atmega328p" CACHE STRING "AVR parts the firmware is built for")
set(INSTINCT_FW_DEFINES_atmega2560 "" CACHE STRING
    "Core switches for the ATmega2560 build (e.g. INSTINCT_COUNTERS=0;INSTINCT_MONITOR=0)")
# The 328P's 2 KB hold the R5 plan with its counters, but with little left for
# a sketch (222 B untouched); a small part is built without them by default,
# as the 2016 planner could not be. Monitor events and flags stay.
set(INSTINCT_FW_DEFINES_atmega328p "INSTINCT_COUNTERS=0" CACHE STRING
    "Core switches for the ATmega328P build (e.g. INSTINCT_COUNTERS=0;INSTINCT_MONITOR=0)")
# The core alone was 13,971 bytes of text when the firmware was added (the
# 2016 planner: 6.0 KB plus 3.9 KB of avr-libc printf/scanf/malloc): over the
# 8 KB target, so the hard budget was 16 KB and firmware.size prints the
# distance to the target. -DINSTINCT_FW_CORE_BUDGET=8192 makes the target hard.
# Raised to 17.5 KB when the plain-line loader (commands.h loadLine: R5 Plan6
# text load 10.2 -> 8.6 ms) took the core alone to 17.2 KB; to 18 KB when
# the check's fused link and group's hand-written record walk took the R5
# text load under its 5 ms target (5.31 -> 4.98 ms) and the core to 17.7 KB.
set(INSTINCT_FW_CORE_BUDGET 18432 CACHE STRING
    "Most bytes of text the core alone (core-<mcu>.a) may take; firmware.size fails above it")
set(INSTINCT_FW_CORE_TARGET 8192 CACHE STRING
    "Bytes of text the core alone should take; firmware.size reports how far it is from it")
# The robot firmware (avr/robot.cpp: the core, the loader, the link) grows
# with the loader too, where no bench figure sees it: firmware.size fails when
# one of its ELFs takes more flash (text + data) than this, 2% over what it
# took when last set (23,892 / 26,938 B on the 2560, 22,832 / 25,770 on the
# 328P, 8- / 16-bit IDs).
set(INSTINCT_FW_ROBOT_FLASH_BUDGET
    "robot-id8-atmega2560=24369|robot-id16-atmega2560=27476|robot-id8-atmega328p=23288|robot-id16-atmega328p=26285"
    CACHE STRING "Most bytes of flash (text + data) each robot firmware ELF may take, NAME=BYTES|...; firmware.size fails above")

# --- 1. the AVR build -------------------------------------------------------
set(fw_avr_dir ${CMAKE_CURRENT_BINARY_DIR}/avr)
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
             -DINSTINCT_FW_MCUS=${fw_mcus_arg}
             ${fw_defines_args}
  INSTALL_COMMAND ""
  # Always run the inner build: it knows its own dependencies (the core
  # headers, the sources).
  BUILD_ALWAYS ON
  USES_TERMINAL_BUILD ON)

# The AVR property (proptests/avr_differential_test.cpp) runs these ELFs.
if(TARGET proptests_avr)
  add_dependencies(proptests_avr firmware_avr)
endif()

# What the AVR build makes, for the tests.
set(fw_files)
set(fw_core_files)
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  list(APPEND fw_core_files ${fw_avr_dir}/core-${mcu}.a)
  list(APPEND fw_files ${fw_avr_dir}/core-${mcu}.a ${fw_avr_dir}/core-image-${mcu}.a)
  foreach(ids 8 16)
    list(APPEND fw_files ${fw_avr_dir}/robot-id${ids}-${mcu}.elf)
  endforeach()
  foreach(ids 8 16)
    foreach(engine ram image)
      list(APPEND fw_files ${fw_avr_dir}/bench-${engine}-id${ids}-${mcu}.elf
                           ${fw_avr_dir}/base-${engine}-id${ids}-${mcu}.elf)
    endforeach()
  endforeach()
endforeach()

# --- 2. the tests -----------------------------------------------------------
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
                 "-DROBOT_BUDGET=${INSTINCT_FW_ROBOT_FLASH_BUDGET}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_size.cmake)

if(NOT TARGET instinct_avr_harness OR NOT TARGET bench_check)
  message(STATUS "firmware: no simavr harness (libsimavr-dev, libelf-dev); the firmware is built but the "
                 "firmware.bench_* tests are not registered")
  return()
endif()

# The firmware's own tests under simavr: the plan store on the real EEPROM
# code with the power cut mid-upload, and the command line's length limit.
add_executable(firmware_tests ${PROJECT_SOURCE_DIR}/firmware/harness/store_power_test.cpp
                              ${PROJECT_SOURCE_DIR}/firmware/harness/line_limit_test.cpp)
target_link_libraries(firmware_tests PRIVATE instinct_avr_harness instinct_host GTest::gtest_main)
target_compile_definitions(firmware_tests PRIVATE INSTINCT_FIRMWARE_DIR="${fw_avr_dir}"
                                                  INSTINCT_FIRMWARE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(firmware_tests firmware_avr)
instinct_warnings(firmware_tests)
gtest_discover_tests(firmware_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The robot link (avr/robot.cpp, `instinct link --sim`): every plan uploaded,
# read back and run against `instinct run --events`, plans replaced while
# running, refused uploads, the line's cost and its saturation (label link).
add_executable(link_tests ${PROJECT_SOURCE_DIR}/firmware/harness/link_test.cpp)
target_link_libraries(link_tests PRIVATE instinct_avr_harness instinct_host GTest::gtest_main)
target_compile_definitions(link_tests PRIVATE INSTINCT_FIRMWARE_DIR="${fw_avr_dir}"
                                              INSTINCT_FIRMWARE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                              INSTINCT_SHARED_PLANS="${INSTINCT_SHARED_PLANS}"
                                              INSTINCT_PLANS="${PROJECT_SOURCE_DIR}/plans"
                                              INSTINCT_EXE="$<TARGET_FILE:instinct>")
add_dependencies(link_tests firmware_avr instinct)
instinct_warnings(link_tests)
gtest_discover_tests(link_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS link TIMEOUT 300)

# fw_bench(NAME PLAN IDS ENGINE MCU [EVENTS] [TWICE] [MAYNOTFIT] [TOODEEP] [LENIENT] [SKIPPED:N]
#          [STRICTFAILS:TEXT] SCENARIOS...):
# one test of `instinct bench ... --format json` through bench_check.
# MAYNOTFIT: the plan may be too big for the part's RAM (the bench must then
# say so); Plan6 with 16-bit IDs built from commands needs more than the
# 328P's 2 KB today. TOODEEP: the part's build must refuse the plan as
# nested deeper than its INSTINCT_MAX_DEPTH, saying so. LENIENT: bench
# --lenient, SKIPPED:N the refused plan lines it must report skipped.
# STRICTFAILS:TEXT: without --lenient the bench must fail, saying TEXT.
function(fw_bench name plan ids engine mcu)
  set(flags)
  set(scenarios)
  foreach(a IN LISTS ARGN)
    if(a STREQUAL "EVENTS")
      list(APPEND scenarios --events)
    elseif(a STREQUAL "TWICE")
      list(APPEND flags --twice)
    elseif(a STREQUAL "MAYNOTFIT")
      list(APPEND flags --allow-error "bytes of RAM")
    elseif(a STREQUAL "TOODEEP")
      list(APPEND flags --expect-error "it nests 12 competence/pattern levels, more than this build's 8")
    elseif(a STREQUAL "LENIENT")
      list(APPEND scenarios --lenient)
    elseif(a MATCHES "^SKIPPED:(.*)$")
      list(APPEND flags --expect-skipped ${CMAKE_MATCH_1})
    elseif(a MATCHES "^STRICTFAILS:(.*)$")
      list(APPEND flags --expect-error "${CMAKE_MATCH_1}")
    else()
      list(APPEND scenarios --scenario ${a})
    endif()
  endforeach()
  add_test(NAME firmware.bench_${name}
           COMMAND bench_check --instinct $<TARGET_FILE:instinct> ${flags} --
                   ${plan} ${scenarios} --target ${mcu} --engine ${engine} --ids ${ids}
                   --firmware ${fw_avr_dir})
  set_tests_properties(firmware.bench_${name} PROPERTIES TIMEOUT 300)
endfunction()

set(fw_scn ${CMAKE_CURRENT_SOURCE_DIR}/scenarios)

# fw_profile(NAME PLAN ARGS...): `instinct bench PLAN ARGS --profile` through
# profile_check (self cycles add up to the net figures, runPlan is there, no
# callback code charged, the figures the same as without --profile).
function(fw_profile name plan)
  add_test(NAME firmware.profile_${name}
           COMMAND profile_check --instinct $<TARGET_FILE:instinct> -- ${plan} ${ARGN} --firmware ${fw_avr_dir})
  set_tests_properties(firmware.profile_${name} PROPERTIES TIMEOUT 300)
endfunction()
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  # The firmware's own plan, every callback (the monitor's too), both stores.
  fw_profile(demo_${mcu}_core ${CMAKE_CURRENT_SOURCE_DIR}/plans/demo.inst --scenario ${fw_scn}/demo.scn
             --target ${mcu} --events)
  fw_profile(demo_${mcu}_image_id16 ${CMAKE_CURRENT_SOURCE_DIR}/plans/demo.inst --scenario ${fw_scn}/demo.scn
             --target ${mcu} --engine image --ids 16 --events)
endforeach()
set(fw_plan6 "${INSTINCT_SHARED_PLANS}/r5/Plan6.inst")
set(fw_diaplan3 "${INSTINCT_SHARED_PLANS}/robotworld/DiaPlan3.inst")
file(GLOB fw_plan6_random CONFIGURE_DEPENDS ${fw_scn}/plan6-random-*.scn)
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  # The firmware's own plan, every engine and width, with and without events.
  foreach(ids 8 16)
    foreach(engine core image)
      fw_bench(demo_${mcu}_${engine}_id${ids} ${CMAKE_CURRENT_SOURCE_DIR}/plans/demo.inst ${ids} ${engine} ${mcu}
               ${fw_scn}/demo.scn)
    endforeach()
  endforeach()
  foreach(engine core image)
    fw_bench(demo_${mcu}_${engine}_events ${CMAKE_CURRENT_SOURCE_DIR}/plans/demo.inst 8 ${engine} ${mcu} EVENTS
             ${fw_scn}/demo.scn)
  endforeach()
  # Releasers at the edges of the int16 range, through the hand-written AVR
  # releaser loops (8-bit IDs, plan in RAM), with and without the monitor.
  fw_bench(edges_${mcu}_core ${CMAKE_CURRENT_SOURCE_DIR}/plans/edges.inst 8 core ${mcu} ${fw_scn}/edges.scn)
  fw_bench(edges_${mcu}_core_events ${CMAKE_CURRENT_SOURCE_DIR}/plans/edges.inst 8 core ${mcu} EVENTS
           ${fw_scn}/edges.scn)
  # The project's bundled plans (plans/), each with its scenario.
  file(GLOB fw_bundled ${PROJECT_SOURCE_DIR}/plans/*.inst)
  foreach(plan IN LISTS fw_bundled)
    get_filename_component(stem ${plan} NAME_WE)
    string(REPLACE "-" "_" tname ${stem})
    string(REGEX REPLACE "\\.inst$" ".scenario" scn ${plan})
    fw_bench(${tname}_${mcu}_core_events ${plan} 8 core ${mcu} EVENTS ${scn})
    fw_bench(${tname}_${mcu}_image ${plan} 8 image ${mcu} ${scn})
  endforeach()
endforeach()

# The largest CE priority of 16-bit IDs in an OR competence (a wrap of the
# 16-bit unsigned int on AVR that the host cannot show), both stores.
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  foreach(engine core image)
    fw_bench(or_priority_max_${mcu}_${engine}_id16 ${CMAKE_CURRENT_SOURCE_DIR}/plans/or-priority-max.inst 16
             ${engine} ${mcu} EVENTS ${fw_scn}/or-priority-max.scn)
  endforeach()
endforeach()

# A plan nested 12 deep: its path does not fit the stack the 328P build
# keeps for it (8), so that build refuses it when it is checked (both
# stores, a clear reason); the 2560 build (16) runs it.
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  set(deep)
  if(mcu STREQUAL "atmega328p")
    set(deep TOODEEP)
  endif()
  foreach(engine core image)
    fw_bench(deep12_${mcu}_${engine} ${CMAKE_CURRENT_SOURCE_DIR}/plans/deep12.inst 8 ${engine} ${mcu} ${deep}
             ${fw_scn}/deep12.scn)
  endforeach()
endforeach()

# The nesting limit itself, per part: a plan nested exactly as deep as the
# build keeps runs; one a level deeper is refused (both stores).
function(fw_chain_plan file depth)
  math(EXPR last "${depth} - 1")
  set(t "// ${depth} competences, each the only child of the one above (generated by firmware/CMakeLists.txt)\n")
  string(APPEND t "R I 0 0 ${depth} ${depth} 1 1\nA D 1 100 10 0 0 4 0 0 0 0 0 0\nA A 200 1 0\n")
  foreach(i RANGE ${last})
    math(EXPR c "100 + ${i}")
    math(EXPR e "130 + ${i}")
    if(i LESS last)
      math(EXPR child "101 + ${i}")
    else()
      set(child 200)
    endif()
    string(APPEND t "A C ${c} 0\nA E ${e} ${c} ${child} 1 0 0 4 0 0 0\n")
  endforeach()
  file(WRITE ${file} "${t}")
endfunction()
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  if(mcu STREQUAL "atmega328p")
    set(limit 8)
  else()
    set(limit 16)
  endif()
  math(EXPR past "${limit} + 1")
  fw_chain_plan(${CMAKE_CURRENT_BINARY_DIR}/nest${limit}.inst ${limit})
  fw_chain_plan(${CMAKE_CURRENT_BINARY_DIR}/nest${past}.inst ${past})
  foreach(engine core image)
    fw_bench(nest_limit_${mcu}_${engine} ${CMAKE_CURRENT_BINARY_DIR}/nest${limit}.inst 8 ${engine} ${mcu}
             ${fw_scn}/deep12.scn)
    add_test(NAME firmware.bench_nest_past_limit_${mcu}_${engine}
             COMMAND bench_check --instinct $<TARGET_FILE:instinct>
                     --expect-error "it nests ${past} competence/pattern levels, more than this build's ${limit}" --
                     ${CMAKE_CURRENT_BINARY_DIR}/nest${past}.inst --scenario ${fw_scn}/deep12.scn --target ${mcu}
                     --engine ${engine} --firmware ${fw_avr_dir})
  endforeach()
endforeach()

# The real plans, when the corpus is there.
if(EXISTS ${fw_plan6})
  foreach(mcu IN LISTS INSTINCT_FW_MCUS)
    foreach(ids 8 16)
      foreach(engine core image)
        set(fit)
        if(mcu STREQUAL "atmega328p")
          set(fit MAYNOTFIT)
        endif()
        fw_bench(plan6_${mcu}_${engine}_id${ids} ${fw_plan6} ${ids} ${engine} ${mcu} ${fit} ${fw_scn}/plan6.scn
                 ${fw_plan6_random})
      endforeach()
    endforeach()
    foreach(engine core image)
      fw_bench(plan6_${mcu}_${engine}_events ${fw_plan6} 8 ${engine} ${mcu} EVENTS TWICE ${fw_scn}/plan6.scn)
    endforeach()
  endforeach()
  fw_profile(plan6_atmega2560_core ${fw_plan6} --scenario ${fw_scn}/plan6.scn --scenario ${fw_scn}/plan6-random-1.scn
             --target atmega2560)
else()
  message(STATUS "firmware: ${fw_plan6} not found; the Plan6 benches are not registered")
endif()
if(EXISTS ${fw_diaplan3})
  foreach(mcu IN LISTS INSTINCT_FW_MCUS)
    fw_bench(diaplan3_${mcu}_core_events ${fw_diaplan3} 8 core ${mcu} EVENTS ${fw_scn}/diaplan3.scn)
    fw_bench(diaplan3_${mcu}_image ${fw_diaplan3} 8 image ${mcu} ${fw_scn}/diaplan3.scn)
  endforeach()
endif()
# A plan with lines the 2016 robot skipped (DiaMonitorPlan3's three
# 'HighByte' lines): --lenient benches it, the AVR refusing and skipping those
# lines as the robot did; without it the bench refuses the plan.
set(fw_diamonitor "${INSTINCT_SHARED_PLANS}/robotworld/DiaMonitorPlan3.inst")
if(EXISTS ${fw_diamonitor})
  fw_bench(diamonitorplan3_atmega2560_core_lenient ${fw_diamonitor} 16 core atmega2560 LENIENT SKIPPED:3
           ${fw_scn}/diamonitorplan3.scn)
  fw_bench(diamonitorplan3_atmega2560_image_lenient ${fw_diamonitor} 16 image atmega2560 LENIENT SKIPPED:0
           ${fw_scn}/diamonitorplan3.scn)
  fw_bench(diamonitorplan3_atmega2560_core_strict ${fw_diamonitor} 16 core atmega2560
           "STRICTFAILS:unknown command 'HighByte'" ${fw_scn}/diamonitorplan3.scn)
endif()
