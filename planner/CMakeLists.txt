# The core: header-only templates (ID width and plan memory are template
# parameters), so a firmware build instantiates exactly what it uses.
add_library(instinct_core INTERFACE)
# The mutation check (proptests/mutation) builds against a mutated copy.
set(INSTINCT_CORE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE PATH "Where the core's headers are")
# instinct/version.h is generated from project(VERSION) beside the build's
# other outputs, so the source tree holds the version in one place only.
set(INSTINCT_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include CACHE INTERNAL "Where the generated instinct/version.h is")
configure_file(version.h.in ${INSTINCT_GENERATED_INCLUDE_DIR}/instinct/version.h @ONLY)
target_include_directories(instinct_core INTERFACE
  $<BUILD_INTERFACE:${INSTINCT_CORE_INCLUDE_DIR}>
  $<BUILD_INTERFACE:${INSTINCT_GENERATED_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Aggregates with default member initialisers (commands.h) need C++14.
target_compile_features(instinct_core INTERFACE cxx_std_14)
# Installed and exported as instinct::planner (see packaging/).
set_target_properties(instinct_core PROPERTIES EXPORT_NAME planner)
add_library(instinct::core ALIAS instinct_core)
add_library(instinct::planner ALIAS instinct_core)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
if(BUILD_TESTING OR INSTINCT_FUZZ)
  add_subdirectory(fuzz)
endif()
