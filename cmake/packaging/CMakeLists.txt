# How users install instinct: `cmake --install` (the core's headers as the
# header-only target instinct::planner, a CMake package config and a
# pkg-config file, the `instinct` tool), and a Debian package of the same
# files made by CPack (`cpack -G DEB` in the build tree).
#
# The core is header-only templates, so its package is architecture
# independent: its CMake and pkg-config files go under share/, where
# find_package and pkg-config look on every multiarch layout.
include(CMakePackageConfigHelpers)

set(INSTINCT_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/instinct CACHE STRING
    "Where the CMake package files are installed, relative to the prefix")
set(INSTINCT_PKGCONFIG_DIR ${CMAKE_INSTALL_DATADIR}/pkgconfig CACHE STRING
    "Where instinct.pc is installed, relative to the prefix")

# --- the core ------------------------------------------------------------------
install(TARGETS instinct_core EXPORT instinctTargets COMPONENT dev)
install(DIRECTORY ${INSTINCT_CORE_INCLUDE_DIR}/instinct ${INSTINCT_GENERATED_INCLUDE_DIR}/instinct
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN "*.h")
install(EXPORT instinctTargets NAMESPACE instinct:: DESTINATION ${INSTINCT_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(instinctConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/instinctConfig.cmake
                              INSTALL_DESTINATION ${INSTINCT_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# 1.x serves a find_package(instinct 1.y) for y up to x; 2.0 would not.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/instinctConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/instinctConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/instinctConfigVersion.cmake
        DESTINATION ${INSTINCT_CMAKE_DIR} COMPONENT dev)
# pkg-config: the prefix is worked out from the .pc file's own place when it
# is read (pcfiledir), so a copy installed under any prefix, or unpacked from
# the .deb anywhere, points at its own headers.
file(RELATIVE_PATH INSTINCT_PC_TO_PREFIX /${INSTINCT_PKGCONFIG_DIR} /)
string(REGEX REPLACE "/$" "" INSTINCT_PC_TO_PREFIX "${INSTINCT_PC_TO_PREFIX}")
configure_file(instinct.pc.in ${CMAKE_CURRENT_BINARY_DIR}/instinct.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/instinct.pc DESTINATION ${INSTINCT_PKGCONFIG_DIR} COMPONENT dev)

# --- the tools -------------------------------------------------------------------
install(TARGETS instinct RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT tools)
# The bundled plans and their scenarios, to try the tool on.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plans/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/plans COMPONENT tools)

# --- the Debian package ------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME instinct)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "the instinct maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Instinct reactive planner: C++14 core headers and the instinct tool")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "The Instinct reactive planner (POSH / Behaviour Oriented Design) rebuilt in C++.\n\
 The header-only core runs on an ATmega2560 as on a PC; this package holds its\n\
 headers with a CMake package (find_package(instinct)) and a pkg-config file,\n\
 and the instinct tool that runs, inspects, checks, benchmarks and draws plans.")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "instinct maintainers <maintainers@users.noreply.instinct.example>")
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE ${PROJECT_HOMEPAGE_URL})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# The tool's run-time dependencies from the libraries it links (Graphviz,
# pugixml, zlib, and simavr and libelf when the AVR harness is in), as
# dpkg-shlibdeps (dpkg-dev) finds their packages: no list here to fall out
# of date. Without it, the packages of Debian 12 are named instead.
find_program(INSTINCT_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(INSTINCT_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  set(deps "libc6, libstdc++6, libgcc-s1, libgvc6, libcgraph6, libpugixml1v5, zlib1g")
  if(TARGET instinct_avr_harness)
    string(APPEND deps ", libsimavr2, libelf1")
  endif()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS ${deps})
  message(STATUS "packaging: no dpkg-shlibdeps (dpkg-dev); the .deb names its dependencies: ${deps}")
endif()
# One package: the tool, the headers and the package files together.
set(CPACK_DEB_COMPONENT_INSTALL OFF)
set(CPACK_STRIP_FILES ON)
include(CPack)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
