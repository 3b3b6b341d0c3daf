cmake_minimum_required(VERSION 3.20)
project(instinct VERSION 1.0.0
        DESCRIPTION "The Instinct reactive planner: a freestanding C++14 core for robots and game agents, and its tools"
        HOMEPAGE_URL "https://github.com/rwortham/Instinct-Planner"
        LANGUAGES C CXX)
# The version above is the only one: instinct --version, instinct/version.h,
# the CMake package, the pkg-config file, the .deb and the Arduino and
# PlatformIO libraries all take it from here.

# The core (planner/) is freestanding C++14; everything on the host is C++17.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(INSTINCT_SANITIZE "Build the host code with AddressSanitizer and UBSan" OFF)
option(INSTINCT_FIRMWARE "Build the AVR firmware (needs avr-g++ and AVR Libc)" ON)
option(INSTINCT_FUZZ "Build the libFuzzer harnesses (needs clang; ctest -L fuzz runs them)" OFF)
option(INSTINCT_BENCH "Build the host benchmarks (bench/; skipped without Google Benchmark)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(InstinctWarnings)
include(CTest)
include(GNUInstallDirs)  # before planner/, whose target names its install include dir

# The read-only corpus of real plans, beside the project (CI always has it).
set(INSTINCT_SHARED_PLANS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/plans" CACHE PATH
    "Folder of the real 2016 plans (tests skip, saying so, when it is absent)")

if(INSTINCT_FUZZ)
  # Every library with libFuzzer's coverage, so the harnesses see the
  # parsers' branches, and with the sanitizers the fuzzers run under.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INSTINCT_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(INSTINCT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
include(GoogleTest)

add_subdirectory(planner)
add_subdirectory(cli)
add_subdirectory(model)
if(BUILD_TESTING)
  add_subdirectory(proptests)  # after model/: the differential property needs instinct_model
endif()
if(INSTINCT_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)  # after cli/: it links instinct_host and runs `instinct`
endif()
if(INSTINCT_FIRMWARE)
  find_program(INSTINCT_AVR_GXX avr-g++)
  if(INSTINCT_AVR_GXX)
    add_subdirectory(firmware)
  else()
    message(STATUS "firmware: avr-g++ not found (gcc-avr, avr-libc, binutils-avr): "
                   "the AVR firmware and its tests are skipped")
  endif()
endif()
# After cli/: install rules, the CMake and pkg-config packages, CPack (.deb).
add_subdirectory(cmake/packaging packaging)
# The Arduino / PlatformIO library, generated from planner/ into build/arduino
# (after cli/: its flash example's plan image is written by `instinct image`).
add_subdirectory(planner/arduino arduino)
# After cli/ and firmware/: the report runs `instinct`, and the release
# gate's tests need the firmware.
add_subdirectory(reports)
