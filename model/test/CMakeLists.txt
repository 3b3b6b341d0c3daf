# The model's tests: agreement with the core on every bundled and real plan
# (traces and state after every cycle), and SPEC examples on the model alone.
file(GLOB model_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT model_tests)
  return()  # no test files yet
endif()
add_executable(model_tests ${model_tests})
target_link_libraries(model_tests PRIVATE instinct_model GTest::gtest_main)
target_compile_definitions(model_tests PRIVATE INSTINCT_SHARED_PLANS="${INSTINCT_SHARED_PLANS}"
                                               INSTINCT_PLANS="${PROJECT_SOURCE_DIR}/plans"
                                               INSTINCT_EXE="$<TARGET_FILE:instinct>")
add_dependencies(model_tests instinct)
instinct_warnings(model_tests)
gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 60)
