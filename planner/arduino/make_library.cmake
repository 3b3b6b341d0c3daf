# Writes the Arduino library folder OUT afresh (see CMakeLists.txt), then
# its zip ZIP. Run as cmake -DSOURCE= -DCORE= -DVERSION_H= -DCONFIGURED=
# -DFLASH_IMAGE= -DOUT= -DZIP= -P make_library.cmake.
file(REMOVE_RECURSE ${OUT})  # no header the core has since dropped stays behind
file(MAKE_DIRECTORY ${OUT}/src/instinct)
file(GLOB headers ${CORE}/*.h)
file(COPY ${headers} ${VERSION_H} DESTINATION ${OUT}/src/instinct)
file(COPY ${SOURCE}/Instinct.h DESTINATION ${OUT}/src)
file(COPY ${SOURCE}/keywords.txt ${SOURCE}/README.md ${CONFIGURED}/library.json DESTINATION ${OUT})
file(COPY ${SOURCE}/examples DESTINATION ${OUT})
file(COPY ${FLASH_IMAGE} DESTINATION ${OUT}/examples/FlashPlan)
# library.properties last: it is the output the build checks for.
file(COPY ${CONFIGURED}/library.properties DESTINATION ${OUT})
get_filename_component(parent ${OUT} DIRECTORY)
get_filename_component(name ${OUT} NAME)
file(REMOVE ${ZIP})
execute_process(COMMAND ${CMAKE_COMMAND} -E tar cf ${ZIP} --format=zip ${name}
                WORKING_DIRECTORY ${parent} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "could not write ${ZIP}")
endif()
