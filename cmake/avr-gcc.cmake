# CMake toolchain file for avr-gcc / avr-g++ (GCC 5.4 or later) and AVR Libc.
#
#   cmake -S firmware/avr -B build-avr -DCMAKE_TOOLCHAIN_FILE=cmake/avr-gcc.cmake
#
# The MCU is not fixed here: one project builds for several, so each target
# adds -mmcu=<mcu> to its compile and link options (see avr_target_mcu()
# below). Options:
#   AVR_TOOLCHAIN_PREFIX  prefix of the tools (default "avr-"), or a full path
#                         prefix such as /opt/avr/bin/avr-
#   AVR_LTO               link-time optimisation (default ON); objects are
#                         built fat, so avr-size of an object or archive still
#                         shows its real code size
#   AVR_F_CPU             clock in Hz, defined as F_CPU (default 16000000)

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)

if(NOT AVR_TOOLCHAIN_PREFIX)
  set(AVR_TOOLCHAIN_PREFIX "avr-")
endif()
set(AVR_LTO ON CACHE BOOL "Build the AVR code with link-time optimisation")
set(AVR_F_CPU 16000000 CACHE STRING "AVR clock in Hz (F_CPU)")

# Pass the settings on to try_compile projects, which re-read this file.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES AVR_TOOLCHAIN_PREFIX AVR_LTO AVR_F_CPU)

find_program(AVR_GCC ${AVR_TOOLCHAIN_PREFIX}gcc REQUIRED)
find_program(AVR_GXX ${AVR_TOOLCHAIN_PREFIX}g++ REQUIRED)
find_program(AVR_GCC_AR ${AVR_TOOLCHAIN_PREFIX}gcc-ar)
find_program(AVR_GCC_RANLIB ${AVR_TOOLCHAIN_PREFIX}gcc-ranlib)
find_program(AVR_AR ${AVR_TOOLCHAIN_PREFIX}ar REQUIRED)
find_program(AVR_RANLIB ${AVR_TOOLCHAIN_PREFIX}ranlib REQUIRED)
find_program(AVR_OBJCOPY ${AVR_TOOLCHAIN_PREFIX}objcopy REQUIRED)
find_program(AVR_OBJDUMP ${AVR_TOOLCHAIN_PREFIX}objdump)
find_program(AVR_NM ${AVR_TOOLCHAIN_PREFIX}nm)
find_program(AVR_SIZE ${AVR_TOOLCHAIN_PREFIX}size REQUIRED)

set(CMAKE_C_COMPILER ${AVR_GCC})
set(CMAKE_CXX_COMPILER ${AVR_GXX})
set(CMAKE_ASM_COMPILER ${AVR_GCC})
# Archives of LTO objects need the plugin-aware wrappers.
if(AVR_LTO AND AVR_GCC_AR AND AVR_GCC_RANLIB)
  set(CMAKE_AR ${AVR_GCC_AR} CACHE FILEPATH "Archiver" FORCE)
  set(CMAKE_RANLIB ${AVR_GCC_RANLIB} CACHE FILEPATH "Ranlib" FORCE)
else()
  set(CMAKE_AR ${AVR_AR} CACHE FILEPATH "Archiver" FORCE)
  set(CMAKE_RANLIB ${AVR_RANLIB} CACHE FILEPATH "Ranlib" FORCE)
endif()
set(CMAKE_OBJCOPY ${AVR_OBJCOPY} CACHE FILEPATH "objcopy" FORCE)
set(CMAKE_SIZE ${AVR_SIZE} CACHE FILEPATH "size" FORCE)

# No operating system, no shared libraries: test the compilers without linking
# (a link would need an -mmcu).
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_EXECUTABLE_SUFFIX_C ".elf")
set(CMAKE_EXECUTABLE_SUFFIX_CXX ".elf")

# Only AVR Libc: never search the host for libraries or headers.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# C++14, no exceptions, no RTTI, no thread-safe statics (there are no threads,
# and AVR Libc has no __cxa_guard_*), every function and object in its own
# section so that --gc-sections drops what is not called.
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# -Os here too, so that a build with no CMAKE_BUILD_TYPE is not built at -O0.
# No switch-to-table conversion: AVR Libc puts such tables in .rodata, which
# is RAM on AVR (and the tables cost more flash than the branches here).
set(_avr_common "-Os -ffunction-sections -fdata-sections -fno-tree-switch-conversion -mrelax -DF_CPU=${AVR_F_CPU}UL")
if(AVR_LTO)
  string(APPEND _avr_common " -flto -ffat-lto-objects")
endif()
set(CMAKE_C_FLAGS_INIT "${_avr_common}")
set(CMAKE_CXX_FLAGS_INIT "${_avr_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "-x assembler-with-cpp")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections -mrelax")
# -Os is in the base flags, so a build with no build type, or MinSizeRel, is
# optimised for size. CMake puts its own per-type defaults after these (-O3
# for Release, -O2 for RelWithDebInfo), which would win; firmware/avr takes
# them out again, another project should do likewise or use MinSizeRel.

# avr_target_mcu(target mcu): compile and link target for one AVR part.
function(avr_target_mcu target mcu)
  target_compile_options(${target} PRIVATE -mmcu=${mcu})
  target_link_options(${target} PRIVATE -mmcu=${mcu})
endfunction()
