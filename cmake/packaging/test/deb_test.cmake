# package.deb (see CMakeLists.txt). Run as
#   cmake -DBUILD_DIR= -DWORK_DIR= -DCPACK= -DDPKG= -DDPKG_DEB= -DTOOL= -DVERSION= -P deb_test.cmake

include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
run("cpack" ${CPACK} -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${WORK_DIR}/out)
file(GLOB debs ${WORK_DIR}/out/instinct_*.deb)
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "cpack made ${n} packages instinct_*.deb, not one: ${debs}")
endif()
list(GET debs 0 deb)
message("package: ${deb}")

# The control fields: name, the one version, and the dependencies found.
run("dpkg-deb -f" ${DPKG_DEB} -f ${deb} Package Version Architecture Depends)
message("${out}")
foreach(want "Package: instinct\n" "Version: ${VERSION}\n" "Depends: [^\n]*libc6")
  if(NOT out MATCHES "${want}")
    message(FATAL_ERROR "the package's control fields do not match '${want}':\n${out}")
  endif()
endforeach()

run("dpkg-deb -c" ${DPKG_DEB} -c ${deb})
message("dpkg -c:\n${out}")
foreach(f usr/bin/instinct usr/include/instinct/engine.h usr/include/instinct/version.h
          usr/share/cmake/instinct/instinctConfig.cmake usr/share/pkgconfig/instinct.pc
          usr/share/doc/instinct/plans/latching.inst usr/share/doc/instinct/CHANGELOG.md)
  if(NOT out MATCHES " \\./${f}\n")
    message(FATAL_ERROR "the package holds no ${f}")
  endif()
endforeach()

# Unpacked into a scratch root, as dpkg -i would install it.
set(root ${WORK_DIR}/root)
run("dpkg -x" ${DPKG} -x ${deb} ${root})
set(tool ${root}/usr/bin/instinct)
run("instinct --version" ${tool} --version)
message("${tool} --version: ${out}")
if(NOT out STREQUAL "instinct ${VERSION}\n")
  message(FATAL_ERROR "instinct --version printed '${out}', not 'instinct ${VERSION}'")
endif()

set(plans ${root}/usr/share/doc/instinct/plans)
run("the packaged instinct run" ${tool} run ${plans}/latching.inst --scenario ${plans}/latching.scenario)
set(packaged "${out}")
message("instinct run latching.inst (packaged):\n${packaged}")
run("the build's instinct run" ${TOOL} run ${plans}/latching.inst --scenario ${plans}/latching.scenario)
if(NOT packaged STREQUAL out)
  message(FATAL_ERROR "the packaged tool's trace differs from the build's:\n${out}")
endif()
if(NOT packaged MATCHES "action 1 ")
  message(FATAL_ERROR "the trace shows no call of action 1 (Cool)")
endif()
