# A user's project that embeds the planner, as the README tells them to:
# find the installed package, link instinct::planner. Built by the
# package.cmake_consumer test against a copy installed in a scratch prefix.
cmake_minimum_required(VERSION 3.14)
project(instinct_consumer LANGUAGES CXX)

set(WANT_VERSION 1.0 CACHE STRING "Version asked of find_package (the test asks for 2.0 too, which must fail)")
find_package(instinct ${WANT_VERSION} REQUIRED)
message(STATUS "instinct ${instinct_VERSION} found in ${instinct_DIR}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE instinct::planner)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
