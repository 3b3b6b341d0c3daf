// Instinct: the Instinct reactive planner for Arduino and PlatformIO.
//
//   #include <Instinct.h>
//
// brings in the whole core: instinct::Planner (a plan built in RAM from the
// text commands, instinct::runCommand), instinct::ImagePlanner (a plan held
// in flash as a binary image), their callbacks (instinct::Env) and the
// version (INSTINCT_VERSION_STRING). See the examples, and SPEC.md for what
// a plan cycle does.
#pragma once

// The core is C++14 (aggregates with default member initialisers). The
// Arduino IDE compiles sketches with -std=gnu++11 unless told otherwise.
#if __cplusplus < 201402L
#error "The Instinct library needs C++14. Arduino IDE 1.8 / arduino-cli: add compiler.cpp.extra_flags=-std=gnu++14 to platform.local.txt beside the board package's platform.txt (or arduino-cli compile --build-property compiler.cpp.extra_flags=-std=gnu++14). PlatformIO: build_unflags = -std=gnu++11 and build_flags = -std=gnu++14 in platformio.ini."
#endif

// Arduino.h, which every sketch includes first, defines function-like
// macros with common names (bit, min, max, abs, round, sq, word, ...): the
// core uses none of them as a name, so it reads the same after Arduino.h
// (the example builds include Arduino.h first, as the IDE does).
#include "instinct/commands.h"
#include "instinct/image.h"
#include "instinct/version.h"

