// The scenario board: the robot firmware's senses and actions are a
// scenario's world (SPEC §13), the tables of world.cpp, set over the link so
// that under simavr the firmware runs a plan as `instinct run` does:
//   !world NS NA   room for NS sense and NA action IDs (before the first upload)
//   !ws ID, !wa ID one sense / action ID of the world, in ascending order
//   !s ID V        from now on sense ID reads V
//   !a ID S        from now on action ID returns S (0 F, 1 S, 2 P, 3 E)
// IDs the world does not know read 0 and return SUCCESS.
#include <avr/pgmspace.h>

#include "fw/board.h"
#include "fw/words.h"
#include "fw/world.h"

namespace fw {
namespace board {

namespace {

void say(char* reply, const char* text) {
  while ((*reply++ = static_cast<char>(pgm_read_byte(text++)))) {
  }
}

}  // namespace

void begin() {}

int16_t readSense(uint16_t senseId) { return worldSense(senseId); }

instinct::Status executeAction(uint16_t actionId, int16_t, bool) { return worldAction(actionId); }

bool command(const char* line, char* reply, bool& ok) {
  int32_t a = 0, b = 0;
  const char* p = line;
  reply[0] = '\0';
  if (isWord(line, PSTR("!world"))) {
    p += 6;
    ok = number(p, a) && number(p, b) && !*p && a >= 0 && b >= 0 && a < 4096 && b < 4096 &&
         worldBegin(static_cast<uint16_t>(a), static_cast<uint16_t>(b));
    if (!ok) say(reply, PSTR("no room for the world (set it before the first upload)"));
  } else if (isWord(line, PSTR("!ws")) || isWord(line, PSTR("!wa"))) {
    const bool sense = line[2] == 's';
    p += 3;
    ok = number(p, a) && !*p && a >= 0 && a <= 0xFFFF &&
         (sense ? worldAddSense(static_cast<uint16_t>(a)) : worldAddAction(static_cast<uint16_t>(a)));
    if (!ok) say(reply, PSTR("not the next ID of the world"));
  } else if (isWord(line, PSTR("!s")) || isWord(line, PSTR("!a"))) {
    const bool sense = line[1] == 's';
    p += 2;
    ok = number(p, a) && number(p, b) && !*p && a >= 0 && a <= 0xFFFF &&
         (sense ? b >= -32768 && b <= 32767 : b >= 0 && b <= 3);
    if (ok && sense) worldSetSense(static_cast<uint16_t>(a), static_cast<int16_t>(b));
    if (ok && !sense) worldSetAction(static_cast<uint16_t>(a), static_cast<instinct::Status>(b));
    if (!ok) say(reply, PSTR("expected ID and value"));
  } else {
    return false;
  }
  return true;
}

const char* name() { return PSTR("scenario"); }

}  // namespace board
}  // namespace fw
