# The reference model: an executable specification of SPEC.md (host C++17,
# standard library). It shares no execution code with planner/; it uses the
# core's vocabulary types and Env/Monitor interfaces and the host's plan
# description.
add_library(instinct_model STATIC
  src/build.cpp        # §1, §2: the plan as a tree of objects, state()
  src/releaser.cpp     # §3
  src/plan_cycle.cpp   # §4
  src/nodes.cpp        # §5, §6
  src/competence.cpp   # §7
  src/pattern.cpp      # §8
  src/timers.cpp       # §9
  src/monitor.cpp      # §10
  src/snapshot.cpp     # §2: runtime state out and back in
)
target_include_directories(instinct_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(instinct_model PUBLIC instinct_host)
instinct_warnings(instinct_model)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
