// What the robot firmware (robot.cpp) needs from the robot it runs on: its
// senses and actions, and any commands of its own. A real robot implements
// these over its sensors and motors; board_scenario.cpp implements them over
// a scenario's world (SPEC §13) set from the link, for simavr.
#pragma once
#include <stdint.h>

#include <instinct/types.h>

namespace fw {
namespace board {

// Once, before the link starts.
void begin();
// The planner's callbacks (SPEC §3, §6).
int16_t readSense(uint16_t senseId);
instinct::Status executeAction(uint16_t actionId, int16_t value, bool checkForComplete);

// A line starting with '!' that the firmware itself does not know. Returns
// false when the board does not know it either; otherwise writes the reply
// (at most 48 characters, no newline) to `reply` and sets `ok`.
bool command(const char* line, char* reply, bool& ok);
// The board's name, for !hello (a flash string).
const char* name();

}  // namespace board
}  // namespace fw
