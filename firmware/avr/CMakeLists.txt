# The AVR firmware: a project of its own, configured with the AVR toolchain
# (cmake/avr-gcc.cmake). The host build (firmware/CMakeLists.txt) runs it as
# an external project; it can also be configured alone:
#
#   cmake -S firmware/avr -B build-avr -DCMAKE_TOOLCHAIN_FILE=cmake/avr-gcc.cmake \
#         -DINSTINCT_CORE_INCLUDE_DIR=planner/include
#
# For each MCU it builds
#   core-<mcu>.a              the core alone, 8-bit IDs: RAM planner + command
#                             interpreter + engine, instantiated explicitly (core.cpp)
#   core-image-<mcu>.a        the image planner + engine over flash (core_image.cpp)
# and, for 8- and 16-bit IDs (id8, id16), the bench firmware (bench.cpp),
# which takes any plan and scenario over USART0:
#   bench-ram-id<N>-<mcu>.elf    plan sent as text commands, built in RAM
#   bench-image-id<N>-<mcu>.elf  plan written by the harness into flash as an image
#   base-<engine>-id<N>-<mcu>.elf  the same without the core (stubs), whose size
#                             is subtracted to get what the core costs in flash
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
set(INSTINCT_FW_MCUS "atmega2560;atmega328p" CACHE STRING "AVR parts to build for")
# Per-MCU core switches (config.h), e.g. -DINSTINCT_FW_DEFINES_atmega328p=INSTINCT_COUNTERS=0;INSTINCT_MONITOR=0
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  set(INSTINCT_FW_DEFINES_${mcu} "" CACHE STRING "Compile definitions of the core for ${mcu}")
endforeach()
# Flash kept in the image builds for the plan image the harness writes in:
# below 32 KB (the largest AVR array) on the 2560, room left for the program on the 328P.
set(INSTINCT_FW_IMAGE_AREA_atmega2560 30720 CACHE STRING "Bytes of flash for a plan image (ATmega2560)")
set(INSTINCT_FW_IMAGE_AREA_atmega328p 12288 CACHE STRING "Bytes of flash for a plan image (ATmega328P)")
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  if(NOT DEFINED INSTINCT_FW_IMAGE_AREA_${mcu})
    set(INSTINCT_FW_IMAGE_AREA_${mcu} 4096)
  endif()
endforeach()

set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

set(fw_sources bench.cpp world.cpp serial.cpp memory.cpp)
set(all_outputs)
set(fw_elfs)

function(fw_common target mcu)
  avr_target_mcu(${target} ${mcu})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${INSTINCT_CORE_INCLUDE_DIR})
  target_compile_definitions(${target} PRIVATE ${INSTINCT_FW_DEFINES_${mcu}})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  # The core alone, and the image engine alone (8-bit IDs), for firmware.size.
  add_library(core-${mcu} STATIC core.cpp)
  add_library(core-image-${mcu} STATIC core_image.cpp)
  foreach(lib core-${mcu} core-image-${mcu})
    fw_common(${lib} ${mcu})
    set_target_properties(${lib} PROPERTIES PREFIX "" OUTPUT_NAME ${lib})
    list(APPEND all_outputs $<TARGET_FILE:${lib}>)
  endforeach()

  # The bench firmware (bench.cpp) and its baseline without the core.
  foreach(ids 8 16)
    foreach(engine ram image)
      foreach(kind bench base)
        set(elf ${kind}-${engine}-id${ids}-${mcu})
        add_executable(${elf} ${fw_sources})
        fw_common(${elf} ${mcu})
        target_compile_definitions(${elf} PRIVATE FW_ID_BITS=${ids} FW_IMAGE_AREA=${INSTINCT_FW_IMAGE_AREA_${mcu}})
        if(engine STREQUAL "image")
          target_compile_definitions(${elf} PRIVATE FW_IMAGE=1)
        endif()
        if(kind STREQUAL "base")
          target_compile_definitions(${elf} PRIVATE FW_BASELINE=1)
        endif()
        target_link_options(${elf} PRIVATE -Wl,-Map=${CMAKE_BINARY_DIR}/${elf}.map)
        # The link-time code's frame sizes and assembly, kept beside the ELF
        # (<elf>.elf.ltrans*.ltrans.su and .s): `instinct check --target`
        # bounds the stack from them. Neither changes the code.
        target_link_options(${elf} PRIVATE -fstack-usage -save-temps)
        add_custom_command(TARGET ${elf} POST_BUILD
                           COMMAND ${CMAKE_SIZE} --format=avr --mcu=${mcu} $<TARGET_FILE:${elf}>
                           VERBATIM)
        list(APPEND all_outputs $<TARGET_FILE:${elf}>)
        # One link at a time: -save-temps names some of LTO's files after the
        # libraries, not the ELF, so two links side by side (make -j) trip
        # over each other's (an lto1 "unexpected file name" crash).
        if(fw_elfs)
          list(GET fw_elfs -1 previous)
          add_dependencies(${elf} ${previous})
        endif()
        list(APPEND fw_elfs ${elf})
      endforeach()
    endforeach()
  endforeach()
endforeach()

# The plan store firmware (store.cpp): the two-slot store on the real
# EEPROM, for the harness's power-cut test.
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  set(elf store-id8-${mcu})
  add_executable(${elf} store.cpp serial.cpp)
  fw_common(${elf} ${mcu})
  list(GET fw_elfs -1 previous)
  add_dependencies(${elf} ${previous})  # one link at a time (see above)
  list(APPEND all_outputs $<TARGET_FILE:${elf}>)
  list(APPEND fw_elfs ${elf})
endforeach()

# The robot firmware (robot.cpp): a plan at a set rate, uploaded, controlled
# and watched over USART0 (fw/link.h), senses and actions from the scenario
# board (board_scenario.cpp); `instinct link --sim` runs it in simavr.
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  foreach(ids 8 16)
    set(elf robot-id${ids}-${mcu})
    add_executable(${elf} robot.cpp board_scenario.cpp world.cpp serial.cpp memory.cpp)
    fw_common(${elf} ${mcu})
    target_compile_definitions(${elf} PRIVATE FW_ID_BITS=${ids})
    target_link_options(${elf} PRIVATE -Wl,-Map=${CMAKE_BINARY_DIR}/${elf}.map)
    list(GET fw_elfs -1 previous)
    add_dependencies(${elf} ${previous})  # one link at a time (see above)
    list(APPEND all_outputs $<TARGET_FILE:${elf}>)
    list(APPEND fw_elfs ${elf})
  endforeach()
endforeach()

# avr-size of everything, once all of it is built.
add_custom_target(sizes ALL
                  COMMAND ${CMAKE_COMMAND} -E echo "avr-size of the core alone (archives) and of each firmware:"
                  COMMAND ${CMAKE_SIZE} ${all_outputs}
                  VERBATIM)
foreach(mcu IN LISTS INSTINCT_FW_MCUS)
  add_dependencies(sizes core-${mcu} core-image-${mcu})
endforeach()
add_dependencies(sizes ${fw_elfs})

# The list of what was built, for the host build's tests.
set(manifest)
foreach(f IN LISTS all_outputs)
  string(APPEND manifest "${f}\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/outputs.txt CONTENT "${manifest}")
