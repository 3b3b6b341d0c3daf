# Host side: plan files, names, scenarios, traces (instinct_host) and the
# `instinct` command-line tool.
add_library(instinct_host STATIC
  src/plan_desc.cpp
  src/plan_file.cpp
  src/scenario.cpp
  src/trace.cpp
  src/footprint.cpp
  src/state.cpp)
target_include_directories(instinct_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(instinct_host PUBLIC instinct_core)
instinct_warnings(instinct_host)

add_executable(instinct
  src/main.cpp
  src/commands/run.cpp
  src/commands/info.cpp)
# instinct_model (model/) is defined after this folder; CMake resolves the
# name when it generates the build.
target_link_libraries(instinct PRIVATE instinct_host instinct_model CLI11::CLI11)
instinct_warnings(instinct)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
