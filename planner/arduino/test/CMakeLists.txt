# The Arduino library's tests:
#
# arduino.library: the generated folder and zip as the IDE and PlatformIO
#   read them (check_library.py).
# arduino.example_<sketch>_<mcu>: every example built as the Arduino IDE
#   builds it for the Mega 2560 and the Uno (build_sketch.py), against the
#   stand-in core in core/ as the real one is not installed; prints the
#   sizes and fails when the sketch warns or does not fit; then, with
#   simavr, runs it and checks what it prints.
# arduino.needs_cxx14: with the IDE's default -std=gnu++11, Instinct.h stops
#   with its message saying how to ask for C++14.
# arduino.example_plans: the examples' plans pass `instinct check`.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_FOUND)
  message(STATUS "arduino: no python3; the Arduino library's tests are skipped")
  add_test(NAME arduino.library COMMAND ${CMAKE_COMMAND} -E echo "arduino tests skipped: python3 not found")
  set_tests_properties(arduino.library PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  return()
endif()
set(lib_dir ${PROJECT_BINARY_DIR}/arduino/Instinct)
add_test(NAME arduino.library
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_library.py ${lib_dir}
                 ${PROJECT_BINARY_DIR}/arduino/Instinct-${PROJECT_VERSION}.zip ${PROJECT_VERSION}
                 ${INSTINCT_CORE_INCLUDE_DIR}/instinct)
set_tests_properties(arduino.library PROPERTIES LABELS arduino)

foreach(example SerialPlan FlashPlan)
  add_test(NAME arduino.example_plan_${example}
           COMMAND instinct check ${PROJECT_SOURCE_DIR}/planner/arduino/examples/${example}/plan.inst --strict)
  set_tests_properties(arduino.example_plan_${example} PROPERTIES LABELS arduino)
endforeach()

find_program(INSTINCT_ARDUINO_AVR_GXX avr-g++)
if(NOT INSTINCT_ARDUINO_AVR_GXX OR NOT INSTINCT_FIRMWARE)
  if(NOT INSTINCT_ARDUINO_AVR_GXX)
    set(why "arduino examples skipped: avr-g++ not found (gcc-avr, avr-libc, binutils-avr)")
  else()
    set(why "arduino examples skipped: INSTINCT_FIRMWARE=OFF (no AVR builds in this configuration)")
  endif()
  message(STATUS ${why})
  add_test(NAME arduino.examples COMMAND ${CMAKE_COMMAND} -E echo ${why})
  set_tests_properties(arduino.examples PROPERTIES LABELS arduino SKIP_REGULAR_EXPRESSION "skipped")
  return()
endif()
get_filename_component(avr_bin ${INSTINCT_ARDUINO_AVR_GXX} DIRECTORY)
# With the simavr harness (libsimavr-dev, libelf-dev), each example also
# runs on the simulated part (sketch_run) and must print what it should.
set(runner)
if(TARGET instinct_avr_harness)
  find_path(INSTINCT_SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
endif()
if(INSTINCT_SIMAVR_INCLUDE_DIR)
  add_executable(sketch_run sketch_run.cpp)
  target_include_directories(sketch_run SYSTEM PRIVATE ${INSTINCT_SIMAVR_INCLUDE_DIR})
  target_link_libraries(sketch_run PRIVATE instinct_avr_harness)
  instinct_warnings(sketch_run)
  set(runner --runner $<TARGET_FILE:sketch_run>)
else()
  message(STATUS "arduino: no simavr harness; the examples are built but not run")
endif()
# SerialPlan: its plan typed in at 100 ms, every line accepted; then at 2 s
# the counters of the Wander drive (3) and of its action (12), and of an
# element the plan does not have. The stand-in core's pins read no light
# and no bump, so Wander runs every plan cycle: its counters must have
# risen (`D C` replies ID, executions, successes).
set(run_SerialPlan --run-ms 2500 --type "@100:${PROJECT_SOURCE_DIR}/planner/arduino/examples/SerialPlan/plan.inst"
                   --type "2000:D C 3" --type "2000:D C 12" --type "2100:D C 99"
                   --expect "1:Instinct ${PROJECT_VERSION}: send a plan"
                   --expect "1:3 [1-9][0-9]* [1-9][0-9]*$" --expect "1:12 [1-9][0-9]* [1-9][0-9]*$"
                   --expect "1:refused: NotFound at column 5$" --forbid "refused: [^N]")
# FlashPlan: the image attaches, and with no echo (range 400) and no bump
# Cruise drives on (action 1, 200), ten plan cycles a second.
set(run_FlashPlan --run-ms 1500 --expect "1:plan image by instinct ${PROJECT_VERSION}: running, 94 bytes of RAM$"
                  --expect "10:action 1 200$")

# Boards: MCU, ARDUINO_<board> define, upload.maximum_size and
# upload.maximum_data_size from the core's boards.txt.
set(board_atmega2560 AVR_MEGA2560 253952 8192)
set(board_atmega328p AVR_UNO 32256 2048)
foreach(example SerialPlan FlashPlan)
  set(symbols)
  if(example STREQUAL "FlashPlan")
    set(symbols --flash-symbol planImage)  # the plan stays in flash
  endif()
  set(run)
  if(runner)
    set(run ${runner} ${run_${example}})
  endif()
  foreach(mcu atmega2560 atmega328p)
    list(GET board_${mcu} 0 board)
    list(GET board_${mcu} 1 max_flash)
    list(GET board_${mcu} 2 max_ram)
    add_test(NAME arduino.example_${example}_${mcu}
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/build_sketch.py
                     --sketch ${lib_dir}/examples/${example} --library ${lib_dir}
                     --core ${CMAKE_CURRENT_SOURCE_DIR}/core --mcu ${mcu} --board ${board}
                     --max-flash ${max_flash} --max-ram ${max_ram} --tools ${avr_bin}/avr- ${symbols} ${run}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/${example}-${mcu})
    set_tests_properties(arduino.example_${example}_${mcu} PROPERTIES LABELS arduino TIMEOUT 120)
  endforeach()
endforeach()
add_test(NAME arduino.needs_cxx14
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/build_sketch.py
                 --sketch ${lib_dir}/examples/SerialPlan --library ${lib_dir}
                 --core ${CMAKE_CURRENT_SOURCE_DIR}/core --mcu atmega328p --board AVR_UNO
                 --max-flash 32256 --max-ram 2048 --tools ${avr_bin}/avr- --std none
                 --expect-error "The Instinct library needs C++14"
                 --out ${CMAKE_CURRENT_BINARY_DIR}/needs-cxx14)
set_tests_properties(arduino.needs_cxx14 PROPERTIES LABELS arduino)
