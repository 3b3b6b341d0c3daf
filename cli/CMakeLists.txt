# Host side: plan files, names, scenarios, traces (instinct_host) and the
# `instinct` command-line tool.
add_library(instinct_host STATIC
  src/plan_desc.cpp
  src/plan_file.cpp
  src/scenario.cpp
  src/trace.cpp
  src/footprint.cpp
  src/check.cpp
  src/stack_usage.cpp
  src/state.cpp
  src/link.cpp)
target_include_directories(instinct_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The robot link's wire format and line limit, shared with the firmware.
target_include_directories(instinct_host PRIVATE ${PROJECT_SOURCE_DIR}/firmware/avr)
target_link_libraries(instinct_host PUBLIC instinct_core)
instinct_warnings(instinct_host)
include(dia.cmake)  # iVDL drawings (Dia) in and out, plan diagrams (Graphviz)

# Part 4 of instinct check: exhaustive exploration on the reference model.
# Its own library because it needs instinct_model, which needs instinct_host
# (model/ is defined after this folder; CMake resolves the name when it
# generates the build).
add_library(instinct_explore STATIC src/explore.cpp)
target_link_libraries(instinct_explore PUBLIC instinct_host instinct_model)
instinct_warnings(instinct_explore)

add_executable(instinct
  src/main.cpp
  src/commands/run.cpp
  src/commands/info.cpp
  src/commands/bench.cpp
  src/commands/check.cpp
  src/commands/check_target.cpp
  src/commands/check_explore.cpp
  src/commands/dia.cpp
  src/commands/image.cpp
  src/commands/link.cpp
  src/commands/world.cpp)
add_subdirectory(world)  # the Robot World library (instinct world)
# instinct_model (model/) is defined after this folder; CMake resolves the
# name when it generates the build.
target_link_libraries(instinct PRIVATE instinct_host instinct_model instinct_explore instinct_world CLI11::CLI11)
instinct_warnings(instinct)

# instinct bench: JSON output, and the simavr harness of the bench firmware
# for the AVR targets (firmware/harness) when simavr and libelf are there.
# The firmware's ELFs are looked for in this build tree unless --firmware
# says otherwise.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(instinct PRIVATE nlohmann_json::nlohmann_json)
include(${PROJECT_SOURCE_DIR}/firmware/harness/harness.cmake)
if(TARGET instinct_avr_harness)
  target_link_libraries(instinct PRIVATE instinct_avr_harness)
  target_sources(instinct PRIVATE src/commands/bench_profile.cpp)
  target_compile_definitions(instinct PRIVATE INSTINCT_BENCH_AVR=1
                                              INSTINCT_FIRMWARE_DIR="${PROJECT_BINARY_DIR}/firmware/avr")
endif()

if(BUILD_TESTING)
  # bench_check runs `instinct bench --format json` and checks its figures;
  # the firmware tests (firmware/) use it too.
  add_executable(bench_check test/bench_check.cpp)
  target_link_libraries(bench_check PRIVATE nlohmann_json::nlohmann_json)
  instinct_warnings(bench_check)
  # profile_check: the same for `instinct bench --profile` (firmware/ registers its tests).
  add_executable(profile_check test/profile_check.cpp)
  target_link_libraries(profile_check PRIVATE nlohmann_json::nlohmann_json)
  instinct_warnings(profile_check)
  set(bench_plan ${PROJECT_SOURCE_DIR}/plans/latching.inst)
  set(bench_scn ${PROJECT_SOURCE_DIR}/plans/latching.scenario)
  add_test(NAME cli.bench_host
           COMMAND bench_check --instinct $<TARGET_FILE:instinct> --
                   ${bench_plan} --scenario ${bench_scn} --scenario ${PROJECT_SOURCE_DIR}/plans/ramping.scenario
                   --target host --repeat 3)
  add_test(NAME cli.bench_host_image_events
           COMMAND bench_check --instinct $<TARGET_FILE:instinct> --
                   ${bench_plan} --scenario ${bench_scn} --target host --engine image --ids 16 --events --repeat 2)
  if(TARGET instinct_avr_harness)
    set(bench_no_avr "no bench firmware for atmega2560")
  else()
    set(bench_no_avr "only --target host works")
  endif()
  add_test(NAME cli.bench_avr_without_firmware
           COMMAND bench_check --instinct $<TARGET_FILE:instinct> --expect-error ${bench_no_avr} --
                   ${bench_plan} --scenario ${bench_scn} --target atmega2560 --firmware ${CMAKE_CURRENT_BINARY_DIR}/none)
  add_subdirectory(test)
endif()
if(BUILD_TESTING OR INSTINCT_FUZZ)
  add_subdirectory(fuzz)
endif()
