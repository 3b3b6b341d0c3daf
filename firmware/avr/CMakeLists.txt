# The AVR firmware: a project of its own, configured with the AVR toolchain
# (cmake/avr-gcc.cmake). The host build (firmware/CMakeLists.txt) runs it as
# an external project and hands it the generated data headers; it can also be
# configured alone:
#
#   cmake -S firmware/avr -B build-avr -DCMAKE_TOOLCHAIN_FILE=cmake/avr-gcc.cmake \
#         -DINSTINCT_CORE_INCLUDE_DIR=planner/include \
#         -DINSTINCT_FW_DATA_DIR=<dir with plan_data.h> -DINSTINCT_FW_PROGRAMS=plan
#
# For each MCU it builds, with 8-bit element IDs:
#   core-<mcu>.a              the core alone: RAM planner + command interpreter
#                             + engine, instantiated explicitly (core.cpp)
#   core-image-<mcu>.a        the image planner + engine over flash (core_image.cpp)
#   <prog>-ram-<mcu>.elf      plan sent as text commands, built in RAM, then the scenario
#   <prog>-image-<mcu>.elf    plan run from its binary image in flash, then the scenario
#   <prog>-ram-events-<mcu>.elf, <prog>-image-events-<mcu>.elf
#                             the same with a monitor and every event traced
#                             (only where the monitor is compiled in)
# and prints avr-size of all of them.
cmake_minimum_required(VERSION 3.20)
project(instinct_firmware LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()
# Size first whatever the build type: CMake's per-type flags come after the
# toolchain's -Os, so make their -O an -Os too.
foreach(cfg RELEASE RELWITHDEBINFO DEBUG MINSIZEREL)
  string(REGEX REPLACE "(^| )-O[0-3g]?( |$)" "\\1-Os\\2" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
endforeach()

if(NOT CMAKE_SYSTEM_PROCESSOR STREQUAL "avr")
  message(FATAL_ERROR "firmware/avr: configure with -DCMAKE_TOOLCHAIN_FILE=cmake/avr-gcc.cmake")
endif()

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(INSTINCT_CORE_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../planner/include" CACHE PATH
    "The core's include directory (planner/include)")
set(INSTINCT_FW_DATA_DIR "" CACHE PATH "Directory of the generated <prog>_data.h headers")
set(INSTINCT_FW_PROGRAMS "" CACHE STRING "Programs to build, one <prog>_data.h each (a ;-list)")
set(INSTINCT_FW_MCUS "atmega2560;atmega328p" CACHE STRING "AVR parts to build for")
# Per-MCU core switches (config.h), e.g. -DINSTINCT_FW_DEFINES_atmega328p=INSTINCT_COUNTERS=0;INSTINCT_MONITOR=0
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  set(INSTINCT_FW_DEFINES_${mcu} "" CACHE STRING "Compile definitions of the core for ${mcu}")
endforeach()

set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

set(fw_sources serial.cpp scenario.cpp memory.cpp)
set(all_outputs)

function(fw_common target mcu)
  avr_target_mcu(${target} ${mcu})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${INSTINCT_CORE_INCLUDE_DIR})
  target_compile_definitions(${target} PRIVATE ${INSTINCT_FW_DEFINES_${mcu}})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  # The core alone, and the image engine alone.
  add_library(core-${mcu} STATIC core.cpp)
  add_library(core-image-${mcu} STATIC core_image.cpp)
  foreach(lib core-${mcu} core-image-${mcu})
    fw_common(${lib} ${mcu})
    set_target_properties(${lib} PROPERTIES PREFIX "" OUTPUT_NAME ${lib})
    list(APPEND all_outputs $<TARGET_FILE:${lib}>)
  endforeach()

  set(monitor ON)
  if("INSTINCT_MONITOR=0" IN_LIST INSTINCT_FW_DEFINES_${mcu})
    set(monitor OFF)
  endif()

  foreach(prog IN LISTS INSTINCT_FW_PROGRAMS)
    set(header ${INSTINCT_FW_DATA_DIR}/${prog}_data.h)
    if(NOT EXISTS ${header})
      message(STATUS "firmware/avr: ${header} not generated yet; the build will make it")
    endif()
    set(variants ram image)
    if(monitor)
      list(APPEND variants ram-events image-events)
    endif()
    foreach(variant IN LISTS variants)
      set(elf ${prog}-${variant}-${mcu})
      if(variant MATCHES "^ram")
        add_executable(${elf} main_ram.cpp ${fw_sources})
        target_link_libraries(${elf} PRIVATE core-${mcu})
      else()
        add_executable(${elf} main_image.cpp ${fw_sources})
        target_link_libraries(${elf} PRIVATE core-image-${mcu})
      endif()
      fw_common(${elf} ${mcu})
      target_include_directories(${elf} PRIVATE ${INSTINCT_FW_DATA_DIR})
      target_compile_definitions(${elf} PRIVATE FW_DATA_HEADER="${prog}_data.h")
      if(variant MATCHES "events")
        target_compile_definitions(${elf} PRIVATE FW_EVENTS=1)
      endif()
      # The generated header is not a source CMake scans; rebuild when it changes.
      set_property(SOURCE main_ram.cpp main_image.cpp APPEND PROPERTY OBJECT_DEPENDS ${header})
      target_link_options(${elf} PRIVATE -Wl,-Map=${CMAKE_BINARY_DIR}/${elf}.map)
      add_custom_command(TARGET ${elf} POST_BUILD
                         COMMAND ${CMAKE_OBJCOPY} -O ihex -R .eeprom $<TARGET_FILE:${elf}> ${CMAKE_BINARY_DIR}/${elf}.hex
                         VERBATIM)
      list(APPEND all_outputs $<TARGET_FILE:${elf}>)
    endforeach()
  endforeach()
endforeach()

# avr-size of everything, once all of it is built.
add_custom_target(sizes ALL
                  COMMAND ${CMAKE_COMMAND} -E echo "avr-size of the core alone (archives) and of each firmware:"
                  COMMAND ${CMAKE_SIZE} ${all_outputs}
                  VERBATIM)
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  add_dependencies(sizes core-${mcu} core-image-${mcu})
  foreach(prog IN LISTS INSTINCT_FW_PROGRAMS)
    foreach(variant ram image ram-events image-events)
      if(TARGET ${prog}-${variant}-${mcu})
        add_dependencies(sizes ${prog}-${variant}-${mcu})
        add_custom_command(TARGET ${prog}-${variant}-${mcu} POST_BUILD
                           COMMAND ${CMAKE_SIZE} --format=avr --mcu=${mcu} $<TARGET_FILE:${prog}-${variant}-${mcu}>
                           VERBATIM)
      endif()
    endforeach()
  endforeach()
endforeach()

# The list of what was built, for the host build's tests.
set(manifest)
foreach(f IN LISTS all_outputs)
  string(APPEND manifest "${f}\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/outputs.txt CONTENT "${manifest}")
