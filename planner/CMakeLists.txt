# The core: header-only templates (ID width and plan memory are template
# parameters), so a firmware build instantiates exactly what it uses.
add_library(instinct_core INTERFACE)
# The mutation check (proptests/mutation) builds against a mutated copy.
set(INSTINCT_CORE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include CACHE PATH "Where the core's headers are")
target_include_directories(instinct_core INTERFACE ${INSTINCT_CORE_INCLUDE_DIR})
add_library(instinct::core ALIAS instinct_core)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
if(BUILD_TESTING OR INSTINCT_FUZZ)
  add_subdirectory(fuzz)
endif()
