#include "fw/scenario.h"

#include <avr/pgmspace.h>

#include "fw/serial.h"

namespace fw {

namespace {

const Scenario* world = nullptr;

// Index of id in a sorted flash table, or count when it is not there.
uint16_t indexOf(const uint16_t* ids, uint16_t count, uint16_t id) {
  uint16_t lo = 0, hi = count;
  while (lo < hi) {
    const uint16_t mid = static_cast<uint16_t>((lo + hi) / 2);
    const uint16_t m = pgm_read_word(ids + mid);
    if (m == id) return mid;
    if (m < id)
      lo = static_cast<uint16_t>(mid + 1);
    else
      hi = mid;
  }
  return count;
}

char statusLetter(instinct::Status r) {
  static const char kLetters[] PROGMEM = "FSPE";
  return static_cast<char>(pgm_read_byte(kLetters + instinct::statusOf(r)));
}

int16_t readSense(void*, uint16_t id) {
  const uint16_t i = indexOf(world->senseIds, world->senseCount, id);
  const int16_t v = i < world->senseCount ? world->senseValues[i] : 0;
  putFlash(PSTR("sense "));
  putUnsigned(id);
  space();
  putSigned(v);
  newline();
  return v;
}

instinct::Status executeAction(void*, uint16_t id, int16_t value, bool check) {
  const uint16_t i = indexOf(world->actionIds, world->actionCount, id);
  const instinct::Status r = i < world->actionCount ? world->actionStatuses[i] : instinct::SUCCESS;
  putFlash(PSTR("action "));
  putUnsigned(id);
  space();
  putSigned(value);
  put(' ');
  put(check ? '1' : '0');
  putFlash(PSTR(" -> "));
  put(statusLetter(r));
  newline();
  return r;
}

void onEvent(void*, const instinct::MonitorEvent& e) {
  static const char kExecuted[] PROGMEM = "executed";
  static const char kSuccess[] PROGMEM = "success";
  static const char kInProgress[] PROGMEM = "in-progress";
  static const char kFail[] PROGMEM = "fail";
  static const char kError[] PROGMEM = "error";
  static const char kSense[] PROGMEM = "sense";
  static const char* const kNames[] PROGMEM = {kExecuted, kSuccess, kInProgress, kFail, kError, kSense};
  putFlash(PSTR("event "));
  putFlash(static_cast<const char*>(pgm_read_ptr(kNames + static_cast<uint8_t>(e.event))));
  space();
  if (e.event == instinct::Event::Sense) {
    putUnsigned(e.senseID);
    space();
    putSigned(e.value);
  } else {
    putUnsigned(e.id);
  }
  newline();
}

const instinct::Monitor kMonitor = {nullptr, onEvent};

}  // namespace

void beginWorld(const Scenario& s) {
  world = &s;
  for (uint16_t i = 0; i < s.senseCount; ++i) s.senseValues[i] = 0;
  for (uint16_t i = 0; i < s.actionCount; ++i) s.actionStatuses[i] = instinct::SUCCESS;
}

instinct::Env worldEnv() {
  instinct::Env env;
  env.readSense = readSense;
  env.executeAction = executeAction;
  return env;
}

const instinct::Monitor* eventMonitor() { return &kMonitor; }

Step readStep(const Step* p) {
  Step s;
  s.kind = pgm_read_byte(&p->kind);
  s.value = static_cast<int16_t>(pgm_read_word(&p->value));
  s.arg = pgm_read_dword(&p->arg);
  return s;
}

void applyStep(uint8_t kind, int16_t value, uint32_t arg) {
  const uint16_t id = static_cast<uint16_t>(arg);
  if (kind == kStepSense) {
    const uint16_t i = indexOf(world->senseIds, world->senseCount, id);
    if (i < world->senseCount) world->senseValues[i] = value;
  } else if (kind == kStepAction) {
    const uint16_t i = indexOf(world->actionIds, world->actionCount, id);
    if (i < world->actionCount) world->actionStatuses[i] = static_cast<uint8_t>(value);
  }
}

void traceCycle(uint32_t n) {
  putFlash(PSTR("cycle "));
  putUnsigned(n);
  newline();
}

void traceResult(instinct::Status r) {
  putFlash(PSTR("result "));
  put(statusLetter(r));
  newline();
}

}  // namespace fw
