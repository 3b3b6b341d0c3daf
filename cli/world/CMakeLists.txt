# The Instinct Robot World (../shared/WORLD.md) on the planner core: the
# world, its traces in the original's log format, the replay of the
# original's logs, the recorded experiment and snapshots. `instinct world`
# (cli/src/commands/world.cpp) and the benchmark (bench/) use it.
add_library(instinct_world STATIC
  src/world.cpp
  src/trace_log.cpp
  src/replay.cpp
  src/experiment.cpp
  src/snapshot.cpp)
target_include_directories(instinct_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The charts reuse the main report's SVG code (reports/tool; the target is
# defined later, which CMake resolves when it generates the build).
target_link_libraries(instinct_world PUBLIC instinct_host PRIVATE instinct_report_lib)
target_compile_definitions(instinct_world PRIVATE INSTINCT_WORLD_PLANS="${INSTINCT_SHARED_PLANS}/robotworld")
find_package(Threads REQUIRED)
target_link_libraries(instinct_world PRIVATE Threads::Threads)
instinct_warnings(instinct_world)

if(BUILD_TESTING)
  add_executable(world_tests test/world_test.cpp)
  target_link_libraries(world_tests PRIVATE instinct_world GTest::gtest_main)
  target_compile_definitions(world_tests PRIVATE INSTINCT_SHARED_PLANS="${INSTINCT_SHARED_PLANS}"
                                                 INSTINCT_EXE="$<TARGET_FILE:instinct>")
  add_dependencies(world_tests instinct)
  instinct_warnings(world_tests)
  gtest_discover_tests(world_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS world)
endif()
