# The core: header-only templates (ID width and plan memory are template
# parameters), so a firmware build instantiates exactly what it uses.
add_library(instinct_core INTERFACE)
target_include_directories(instinct_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_library(instinct::core ALIAS instinct_core)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
