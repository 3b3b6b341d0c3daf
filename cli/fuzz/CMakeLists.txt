# Fuzz harnesses of the host's parsers (see cmake/InstinctFuzz.cmake).
include(InstinctFuzz)
# The corpus's plans and drawings, not its robot logs (large, and no plans).
file(GLOB shared ${INSTINCT_SHARED_PLANS}/*/*.inst ${INSTINCT_SHARED_PLANS}/*/*.dia)
file(GLOB shared_dia ${INSTINCT_SHARED_PLANS}/*/*.dia)
instinct_fuzz_harness(inst SOURCE inst_fuzz.cpp LIBS instinct_host
  DICT ${INSTINCT_FUZZ_DIR}/commands.dict RUNS 20000 MAX_LEN 32768 SEEDS ${PROJECT_SOURCE_DIR}/plans ${shared})
instinct_fuzz_harness(scenario SOURCE scenario_fuzz.cpp LIBS instinct_host
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict RUNS 50000 MAX_LEN 4096
  SEEDS ${PROJECT_SOURCE_DIR}/plans ${PROJECT_SOURCE_DIR}/firmware/scenarios)
instinct_fuzz_harness(dia SOURCE dia_fuzz.cpp LIBS instinct_host
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/dia.dict RUNS 5000 MAX_LEN 65536
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/dia ${shared_dia})
instinct_fuzz_harness(check SOURCE check_fuzz.cpp LIBS instinct_host
  DICT ${INSTINCT_FUZZ_DIR}/commands.dict RUNS 3000 MAX_LEN 32768 SEEDS ${PROJECT_SOURCE_DIR}/plans ${shared})

# Seeds of planner/fuzz's image harness: the images of every plan there is.
add_executable(image_seeds image_seeds.cpp)
target_link_libraries(image_seeds PRIVATE instinct_host)
instinct_warnings(image_seeds)
add_test(NAME fuzz_seeds.images
         COMMAND image_seeds ${CMAKE_BINARY_DIR}/fuzz-seeds/images ${PROJECT_SOURCE_DIR}/plans ${INSTINCT_SHARED_PLANS})
set_tests_properties(fuzz_seeds.images PROPERTIES FIXTURES_SETUP fuzz_image_seeds LABELS "fuzz;fuzz-replay")
