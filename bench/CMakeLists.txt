# Host benchmarks of the planner with Google Benchmark (bench/README.md).
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "bench: Google Benchmark not found (Debian: libbenchmark-dev): "
                 "the benchmarks and their smoke test are skipped")
  return()
endif()

# Plan and scenario generators and the scenario tables, shared by the
# benchmarks and the make_sweep_plan tool.
add_library(instinct_bench_support STATIC
  plan_gen.cpp
  scenario_gen.cpp
  world_table.cpp)
target_include_directories(instinct_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(instinct_bench_support PUBLIC instinct_host)
instinct_warnings(instinct_bench_support)

add_executable(make_sweep_plan make_sweep_plan.cpp)
target_link_libraries(make_sweep_plan PRIVATE instinct_bench_support)
instinct_warnings(make_sweep_plan)

add_executable(instinct_bench bench_main.cpp)
target_link_libraries(instinct_bench PRIVATE instinct_bench_support benchmark::benchmark)
target_compile_definitions(instinct_bench PRIVATE
  INSTINCT_BENCH_PLANS="${PROJECT_SOURCE_DIR}/plans"
  INSTINCT_BENCH_SHARED_PLANS="${INSTINCT_SHARED_PLANS}")
instinct_warnings(instinct_bench)
if(NOT IS_DIRECTORY "${INSTINCT_SHARED_PLANS}")
  message(STATUS "bench: ${INSTINCT_SHARED_PLANS} (INSTINCT_SHARED_PLANS) is absent: "
                 "only the project's plans and the sweep are benchmarked")
endif()
# Its smoke test compares the benchmark tables' traces with `instinct run`.
add_dependencies(instinct_bench instinct)

# The Robot World: ticks and plan cycles per second for 10 to 10,000 robots.
add_executable(instinct_world_bench world_bench.cpp)
target_link_libraries(instinct_world_bench PRIVATE instinct_world benchmark::benchmark)
target_compile_definitions(instinct_world_bench PRIVATE INSTINCT_BENCH_WORLD_PLANS="${INSTINCT_SHARED_PLANS}/robotworld")
instinct_warnings(instinct_world_bench)

if(BUILD_TESTING)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    # Not timed: every expected benchmark runs, and the tables reproduce the
    # scenarios (against `instinct run` when that tool is built).
    add_test(NAME bench_smoke
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/smoke_check.py
                     --bench $<TARGET_FILE:instinct_bench>
                     --instinct $<TARGET_FILE:instinct>
                     --plans ${PROJECT_SOURCE_DIR}/plans
                     --shared ${INSTINCT_SHARED_PLANS})
    set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 900)
  else()
    message(STATUS "bench: python3 not found: the bench smoke test is skipped")
  endif()
endif()
