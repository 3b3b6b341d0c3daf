# The simavr harness of the bench firmware (avr_harness.cpp), as the library
# instinct_avr_harness, for `instinct bench` (cli/) and the firmware tests.
# Included from cli/CMakeLists.txt, whether or not avr-g++ is there: ELFs
# built elsewhere can be run with `instinct bench --firmware DIR`.
#
# Needs libsimavr and libelf. simavr's pkg-config file requires libelf's,
# which not every system has (libelf-dev); then both are looked for
# directly. Sets INSTINCT_AVR_HARNESS (ON/OFF).
if(TARGET instinct_avr_harness)
  return()
endif()

find_package(PkgConfig QUIET)
set(harness_simavr)
set(harness_elf)
if(PkgConfig_FOUND)
  pkg_check_modules(SIMAVR QUIET IMPORTED_TARGET simavr)
  if(SIMAVR_FOUND)
    set(harness_simavr PkgConfig::SIMAVR)
  endif()
  pkg_check_modules(LIBELF QUIET IMPORTED_TARGET libelf)
  if(LIBELF_FOUND)
    set(harness_elf PkgConfig::LIBELF)
  endif()
endif()
if(NOT harness_simavr)
  find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
  find_library(SIMAVR_LIBRARY simavr)
  if(SIMAVR_INCLUDE_DIR AND SIMAVR_LIBRARY)
    add_library(instinct_simavr INTERFACE)
    target_include_directories(instinct_simavr SYSTEM INTERFACE ${SIMAVR_INCLUDE_DIR})
    target_link_libraries(instinct_simavr INTERFACE ${SIMAVR_LIBRARY})
    set(harness_simavr instinct_simavr)
  endif()
endif()
if(NOT harness_elf)
  find_path(LIBELF_INCLUDE_DIR gelf.h)
  find_library(LIBELF_LIBRARY elf)
  if(LIBELF_INCLUDE_DIR AND LIBELF_LIBRARY)
    add_library(instinct_libelf INTERFACE)
    target_include_directories(instinct_libelf SYSTEM INTERFACE ${LIBELF_INCLUDE_DIR})
    target_link_libraries(instinct_libelf INTERFACE ${LIBELF_LIBRARY})
    set(harness_elf instinct_libelf)
  endif()
endif()

if(harness_simavr AND harness_elf)
  set(INSTINCT_AVR_HARNESS ON)
  add_library(instinct_avr_harness STATIC ${CMAKE_CURRENT_LIST_DIR}/avr_harness.cpp
                                          ${CMAKE_CURRENT_LIST_DIR}/store_harness.cpp
                                          ${CMAKE_CURRENT_LIST_DIR}/link_sim.cpp)
  target_include_directories(instinct_avr_harness PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(instinct_avr_harness PUBLIC instinct_host PRIVATE ${harness_simavr} ${harness_elf})
  instinct_warnings(instinct_avr_harness)
  message(STATUS "firmware harness: simavr and libelf found; `instinct bench` runs AVR targets")
else()
  set(INSTINCT_AVR_HARNESS OFF)
  message(STATUS "firmware harness: simavr (libsimavr-dev) or libelf (libelf-dev) not found; "
                 "`instinct bench` runs the host target only")
endif()
