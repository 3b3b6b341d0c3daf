file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT cli_tests)
  return()  # no test files yet
endif()
add_executable(cli_tests ${cli_tests})
target_link_libraries(cli_tests PRIVATE instinct_host instinct_explore GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE INSTINCT_SHARED_PLANS="${INSTINCT_SHARED_PLANS}"
                                             INSTINCT_PLANS="${PROJECT_SOURCE_DIR}/plans"
                                             INSTINCT_EXE="$<TARGET_FILE:instinct>"
                                             INSTINCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             INSTINCT_FIRMWARE_BUILD_DIR="${PROJECT_BINARY_DIR}/firmware/avr")
add_dependencies(cli_tests instinct)
instinct_warnings(cli_tests)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
