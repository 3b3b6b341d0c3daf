# The packages tested as their users use them.
#
# package.cmake_consumer: `cmake --install` into a scratch prefix, then the
#   out-of-tree project in ../consumer configured, built and run against it
#   with find_package(instinct 1.0); find_package(instinct 2.0) must fail;
#   the same program built with `pkg-config --cflags instinct` alone.
# package.deb: cpack builds the .deb, which is unpacked with dpkg -x into a
#   scratch root; the tool in it answers --version and runs a bundled plan,
#   its trace the same as the build tree's tool gives.
find_program(INSTINCT_PKG_CONFIG pkg-config)
add_test(NAME package.cmake_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DCONSUMER_DIR=${PROJECT_SOURCE_DIR}/cmake/packaging/consumer
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -DPKG_CONFIG=${INSTINCT_PKG_CONFIG}
                 -DVERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(package.cmake_consumer PROPERTIES LABELS package TIMEOUT 120)

find_program(INSTINCT_DPKG_DEB dpkg-deb)
find_program(INSTINCT_DPKG dpkg)
find_program(INSTINCT_DPKG_SHLIBDEPS dpkg-shlibdeps)
get_filename_component(cmake_bin ${CMAKE_COMMAND} DIRECTORY)
find_program(INSTINCT_CPACK cpack HINTS ${cmake_bin})
if(INSTINCT_DPKG_DEB AND INSTINCT_DPKG AND INSTINCT_DPKG_SHLIBDEPS AND INSTINCT_CPACK)
  add_test(NAME package.deb
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/deb
                   -DCPACK=${INSTINCT_CPACK}
                   -DDPKG=${INSTINCT_DPKG}
                   -DDPKG_DEB=${INSTINCT_DPKG_DEB}
                   -DTOOL=$<TARGET_FILE:instinct>
                   -DVERSION=${PROJECT_VERSION}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.cmake)
  set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 180)
else()
  # Registered all the same, so that the skip shows in every ctest run.
  set(why "package.deb skipped: needs cpack, dpkg, dpkg-deb and dpkg-shlibdeps (Debian packages cmake, dpkg, dpkg-dev)")
  message(STATUS ${why})
  add_test(NAME package.deb COMMAND ${CMAKE_COMMAND} -E echo ${why})
  set_tests_properties(package.deb PROPERTIES LABELS package SKIP_REGULAR_EXPRESSION "skipped")
endif()

# The one version, as the tool says it (the build tree's, in every
# configuration, even without dpkg).
add_test(NAME package.version_instinct COMMAND instinct --version)
set_tests_properties(package.version_instinct PROPERTIES LABELS package
                     PASS_REGULAR_EXPRESSION "^instinct ${PROJECT_VERSION}\n$")
