# package.cmake_consumer (see CMakeLists.txt). Run as
#   cmake -DBUILD_DIR= -DWORK_DIR= -DCONSUMER_DIR= -DCXX= -DPKG_CONFIG= -DVERSION= -P consumer_test.cmake

include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f bin/instinct include/instinct/engine.h include/instinct/version.h
          share/cmake/instinct/instinctConfig.cmake share/cmake/instinct/instinctConfigVersion.cmake
          share/cmake/instinct/instinctTargets.cmake share/pkgconfig/instinct.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
file(READ ${prefix}/include/instinct/version.h version_h)
if(NOT version_h MATCHES "INSTINCT_VERSION_STRING \"${VERSION}\"")
  message(FATAL_ERROR "the installed instinct/version.h is not version ${VERSION}:\n${version_h}")
endif()

# The consumer, as a user builds it: only the prefix given, no package
# registry, so that nothing but the installed copy can be found.
set(common -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
           -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
run("configuring the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build ${common})
message("${out}")
if(NOT out MATCHES "instinct ${VERSION} found in ${prefix}/share/cmake/instinct")
  message(FATAL_ERROR "the consumer did not find instinct ${VERSION} in ${prefix}")
endif()
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("running the consumer" ${WORK_DIR}/build/consumer)
message("consumer: ${out}")
if(NOT out MATCHES "instinct ${VERSION}: 3 plan cycles at 35, 28, 24 degrees: Cool ran 2, Idle ran 1")
  message(FATAL_ERROR "the consumer printed something else: ${out}")
endif()

# A version the package does not serve must be refused.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build2 ${common} -DWANT_VERSION=2.0
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(rc EQUAL 0 OR NOT e MATCHES "version: ${VERSION}")
  message(FATAL_ERROR "find_package(instinct 2.0) was not refused as it should be (${rc}):\n${o}\n${e}")
endif()
message("find_package(instinct 2.0) refused, as it should be")

# pkg-config: the same program with the flags the .pc file gives.
if(NOT PKG_CONFIG)
  message("pkg-config not found: the pkg-config part is skipped")
  return()
endif()
set(ENV{PKG_CONFIG_PATH} ${prefix}/share/pkgconfig)
set(ENV{PKG_CONFIG_LIBDIR} ${prefix}/share/pkgconfig)  # no system .pc files
run("pkg-config --modversion" ${PKG_CONFIG} --modversion instinct)
string(STRIP "${out}" v)
if(NOT v STREQUAL VERSION)
  message(FATAL_ERROR "pkg-config says instinct is ${v}, not ${VERSION}")
endif()
run("pkg-config --cflags" ${PKG_CONFIG} --cflags instinct)
separate_arguments(cflags UNIX_COMMAND "${out}")
message("pkg-config --cflags instinct: ${out}")
run("compiling with pkg-config's flags" ${CXX} -std=c++14 -Wall -Wextra -Werror ${cflags}
    ${CONSUMER_DIR}/main.cpp -o ${WORK_DIR}/consumer-pc)
run("running the pkg-config build" ${WORK_DIR}/consumer-pc)
if(NOT out MATCHES "Cool ran 2, Idle ran 1")
  message(FATAL_ERROR "the pkg-config build printed something else: ${out}")
endif()
message("pkg-config build: ${out}")
