# Fuzz harnesses of the core's parsers (see cmake/InstinctFuzz.cmake).
include(InstinctFuzz)
# The corpus's plans, not its robot logs (large, and no plans).
file(GLOB shared_plans ${INSTINCT_SHARED_PLANS}/*/*.inst)
instinct_fuzz_harness(commands SOURCE commands_fuzz.cpp LIBS instinct_core
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/commands.dict RUNS 60000 MAX_LEN 32768
  SEEDS ${PROJECT_SOURCE_DIR}/plans ${shared_plans})
# Its seeds are images of plans/ and ../shared/plans, written by
# cli/fuzz's image_seeds when the tests start.
instinct_fuzz_harness(image SOURCE image_fuzz.cpp LIBS instinct_core RUNS 200000
  SEEDS ${CMAKE_BINARY_DIR}/fuzz-seeds/images SETUP fuzz_image_seeds)
