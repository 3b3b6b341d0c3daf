# The Arduino (1.5 format) and PlatformIO library, generated from planner/
# into the build tree, so that planner/ keeps the project's layout:
#
#   build/arduino/Instinct/            the library folder (copy it into the
#     library.properties, library.json   sketchbook's libraries/, or point
#     keywords.txt, README.md            PlatformIO's lib_extra_dirs at it)
#     src/Instinct.h, src/instinct/*.h
#     examples/SerialPlan/, examples/FlashPlan/
#   build/arduino/Instinct-<version>.zip  for the IDE's "Add .ZIP Library"
#
# FlashPlan's plan_image.h is written at build time by `instinct image`, so
# it always matches the image format.

set(lib_dir ${CMAKE_CURRENT_BINARY_DIR}/Instinct)
set(lib_zip ${CMAKE_CURRENT_BINARY_DIR}/Instinct-${PROJECT_VERSION}.zip)
configure_file(library.properties.in ${CMAKE_CURRENT_BINARY_DIR}/library.properties @ONLY)
configure_file(library.json.in ${CMAKE_CURRENT_BINARY_DIR}/library.json @ONLY)

file(GLOB core_headers CONFIGURE_DEPENDS ${INSTINCT_CORE_INCLUDE_DIR}/instinct/*.h)
file(GLOB_RECURSE examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*)
set(flash_image ${CMAKE_CURRENT_BINARY_DIR}/plan_image.h)
add_custom_command(OUTPUT ${flash_image}
                   COMMAND instinct image ${CMAKE_CURRENT_SOURCE_DIR}/examples/FlashPlan/plan.inst -o ${flash_image}
                   DEPENDS instinct ${CMAKE_CURRENT_SOURCE_DIR}/examples/FlashPlan/plan.inst
                   COMMENT "Writing the FlashPlan example's plan image")
add_custom_command(OUTPUT ${lib_dir}/library.properties ${lib_zip}
                   COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                           -DCORE=${INSTINCT_CORE_INCLUDE_DIR}/instinct
                           -DVERSION_H=${INSTINCT_GENERATED_INCLUDE_DIR}/instinct/version.h
                           -DCONFIGURED=${CMAKE_CURRENT_BINARY_DIR} -DFLASH_IMAGE=${flash_image}
                           -DOUT=${lib_dir} -DZIP=${lib_zip}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/make_library.cmake
                   DEPENDS ${core_headers} ${examples} ${flash_image} ${INSTINCT_GENERATED_INCLUDE_DIR}/instinct/version.h
                           ${CMAKE_CURRENT_BINARY_DIR}/library.properties ${CMAKE_CURRENT_BINARY_DIR}/library.json
                           ${CMAKE_CURRENT_SOURCE_DIR}/Instinct.h ${CMAKE_CURRENT_SOURCE_DIR}/keywords.txt
                           ${CMAKE_CURRENT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/make_library.cmake
                   COMMENT "Generating the Arduino library in ${lib_dir}")
add_custom_target(arduino_library ALL DEPENDS ${lib_dir}/library.properties ${lib_zip})
# The library zip, for users of the .deb and of cmake --install too.
install(FILES ${lib_zip} DESTINATION ${CMAKE_INSTALL_DATADIR}/instinct/arduino COMPONENT dev)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
