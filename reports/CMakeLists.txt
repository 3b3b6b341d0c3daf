# reports/: instinct_report, the main job's report and the release gate
# (README.md here). The gate's tests run where the AVR firmware and the
# simavr harness are built (the Release build of .ci/test).
find_package(nlohmann_json 3 REQUIRED)

add_library(instinct_report_lib STATIC
  tool/json_file.cpp
  tool/process.cpp
  tool/format.cpp
  tool/svg.cpp
  tool/bench_run.cpp
  tool/gate.cpp
  tool/report.cpp)
target_include_directories(instinct_report_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tool)
target_link_libraries(instinct_report_lib PUBLIC nlohmann_json::nlohmann_json)
instinct_warnings(instinct_report_lib)

add_executable(instinct_report tool/main.cpp)
target_link_libraries(instinct_report PRIVATE instinct_report_lib CLI11::CLI11)
instinct_warnings(instinct_report)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
