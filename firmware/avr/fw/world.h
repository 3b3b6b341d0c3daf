// The world a scenario describes (SPEC §13): what each sense reads and what
// each action returns, as the directives set them. The tables live in free
// RAM, sized by the host before the plan arrives.
//
// The core's callbacks (readSense, executeAction, the monitor's onEvent) go
// through small gates that write GPIOR2 on entry and exit, so that the
// harness can take their time out of the core's. Inside, a callback looks
// its ID up and appends one trace record to a buffer; the buffer is printed
// as trace lines after the plan cycle (traceFlush), so that the cycle's time
// with callbacks is that of a cheap sensor, not of the serial line. A full
// buffer is printed from inside the callback, where it is not counted.
#pragma once
#include <stdint.h>

#include <instinct/engine.h>

namespace fw {

// Takes the tables for `senses` sense IDs and `actions` action IDs; false
// when they do not fit in free RAM.
bool worldBegin(uint16_t senses, uint16_t actions);
// The next sense or action ID, in ascending order; false when it is out of
// order or over the count.
bool worldAddSense(uint16_t id);
bool worldAddAction(uint16_t id);
// Directives. IDs the world does not know read 0 and return SUCCESS.
void worldSetSense(uint16_t id, int16_t value);
void worldSetAction(uint16_t id, instinct::Status status);
// What the world answers now, without a trace record (the robot firmware's
// scenario board, board_scenario.cpp).
int16_t worldSense(uint16_t id);
instinct::Status worldAction(uint16_t id);

// Callbacks for the core, through the gates.
instinct::Env worldEnv();
const instinct::Monitor* worldMonitor();

// Prints the buffered records as trace lines, and empties the buffer.
void traceFlush();
void traceCycle(uint32_t n);
void traceResult(instinct::Status r);

// The input line buffer: the same memory as the trace records, which are
// always flushed before the next line is read.
char* lineBuffer();

}  // namespace fw
