#include "fw/world.h"

#include <avr/io.h>
#include <avr/pgmspace.h>

#include "fw/memory.h"
#include "fw/protocol.h"
#include "fw/serial.h"

namespace fw {

namespace {

// One callback the core made, as the trace will print it.
struct Record {
  uint8_t what;   // kSense, kAction, kEvent
  uint8_t extra;  // action: check flag | status << 1; event: its Event
  uint16_t id;    // senseID, actionID, element ID (event) or senseID (sense event)
  int16_t value;  // reading, actionValue, or the sense event's value
};
constexpr uint8_t kSense = 0, kAction = 1, kEvent = 2;

// A plan cycle of Plan6 makes about a dozen callbacks; more than fit here
// are printed from inside the callback. The 328P's 2 KB get a smaller one.
constexpr uint8_t kRecords = RAMEND > 0x1000 ? 32 : 18;
union Buffer {
  Record records[kRecords];
  char line[fwproto::kLineMax + 1];
};
Buffer buffer;
uint8_t recordCount = 0;

uint16_t* senseIds = nullptr;
int16_t* senseValues = nullptr;
uint16_t senseCount = 0, senseCap = 0;
uint16_t* actionIds = nullptr;
uint8_t* actionStatuses = nullptr;
uint16_t actionCount = 0, actionCap = 0;

// Index of id in a sorted table, or count when it is not there.
uint16_t indexOf(const uint16_t* ids, uint16_t count, uint16_t id) {
  uint16_t lo = 0, hi = count;
  while (lo < hi) {
    const uint16_t mid = static_cast<uint16_t>((lo + hi) / 2);
    const uint16_t m = ids[mid];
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

void printRecord(const Record& r) {
  if (r.what == kSense) {
    putFlash(PSTR("sense "));
    putUnsigned(r.id);
    space();
    putSigned(r.value);
  } else if (r.what == kAction) {
    putFlash(PSTR("action "));
    putUnsigned(r.id);
    space();
    putSigned(r.value);
    put(' ');
    put((r.extra & 1) ? '1' : '0');
    putFlash(PSTR(" -> "));
    put(statusLetter(static_cast<instinct::Status>(r.extra >> 1)));
  } else {
    static const char kExecuted[] PROGMEM = "executed";
    static const char kSuccess[] PROGMEM = "success";
    static const char kInProgress[] PROGMEM = "in-progress";
    static const char kFail[] PROGMEM = "fail";
    static const char kError[] PROGMEM = "error";
    static const char kSenseName[] PROGMEM = "sense";
    static const char* const kNames[] PROGMEM = {kExecuted, kSuccess, kInProgress, kFail, kError, kSenseName};
    putFlash(PSTR("event "));
    putFlash(static_cast<const char*>(pgm_read_ptr(kNames + r.extra)));
    space();
    putUnsigned(r.id);
    if (r.extra == static_cast<uint8_t>(instinct::Event::Sense)) {
      space();
      putSigned(r.value);
    }
  }
  newline();
}

void record(uint8_t what, uint8_t extra, uint16_t id, int16_t value) {
  if (recordCount == kRecords) traceFlush();
  Record& r = buffer.records[recordCount++];
  r.what = what;
  r.extra = extra;
  r.id = id;
  r.value = value;
}

}  // namespace

}  // namespace fw

// The callbacks proper. extern "C" and used: the gates below call them by
// name from assembly.
extern "C" {

__attribute__((used)) int16_t fwReadSense(void*, uint16_t id) {
  using namespace fw;
  const uint16_t i = indexOf(senseIds, senseCount, id);
  const int16_t v = i < senseCount ? senseValues[i] : 0;
  record(kSense, 0, id, v);
  return v;
}

__attribute__((used)) instinct::Status fwExecuteAction(void*, uint16_t id, int16_t value, bool check) {
  using namespace fw;
  const uint16_t i = indexOf(actionIds, actionCount, id);
  const instinct::Status r = i < actionCount ? actionStatuses[i] : instinct::SUCCESS;
  record(kAction, static_cast<uint8_t>((check ? 1 : 0) | (instinct::statusOf(r) << 1)), id, value);
  return r;
}

__attribute__((used)) void fwOnEvent(void*, const instinct::MonitorEvent& e) {
  using namespace fw;
  const bool sense = e.event == instinct::Event::Sense;
  record(kEvent, static_cast<uint8_t>(e.event), sense ? e.senseID : e.id, e.value);
}

// The gates: mark GPIOR2, call the callback, mark it again, return. Written
// in assembly so that no register is saved before the first mark or after
// the second: the time between the marks is the callback's alone. They touch
// only r30 (call-clobbered, never an argument) and r1 (always zero), so the
// arguments and the result pass through unchanged.
#define FW_GATE(gate, target)                                                                           \
  __attribute__((naked, used, noinline)) void gate() {                                                  \
    asm volatile("ldi r30, %0\n\t"                                                                      \
                 "out %1, r30\n\t"                                                                      \
                 "call %x2\n\t"                                                                         \
                 "out %1, __zero_reg__\n\t"                                                             \
                 "ret" ::"M"(fwproto::kMarkCallback),                                                   \
                 "I"(fwproto::kGpior2Io), "i"(&target));                                                \
  }
static_assert(fwproto::kMarkCallbackEnd == 0, "the gates write the end mark from the zero register");
FW_GATE(fwReadSenseGate, fwReadSense)
FW_GATE(fwExecuteActionGate, fwExecuteAction)
FW_GATE(fwOnEventGate, fwOnEvent)
#undef FW_GATE

}  // extern "C"

namespace fw {

bool worldBegin(uint16_t senses, uint16_t actions) {
  const size_t bytes = static_cast<size_t>(senses) * 4u + static_cast<size_t>(actions) * 3u;
  uint8_t* p = take(bytes);
  if (!p) return false;
  senseIds = reinterpret_cast<uint16_t*>(p);
  senseValues = reinterpret_cast<int16_t*>(p + 2u * senses);
  actionIds = reinterpret_cast<uint16_t*>(p + 4u * senses);
  actionStatuses = p + 4u * senses + 2u * actions;
  senseCap = senses;
  actionCap = actions;
  return true;
}

bool worldAddSense(uint16_t id) {
  if (senseCount == senseCap || (senseCount && senseIds[senseCount - 1] >= id)) return false;
  senseIds[senseCount] = id;
  senseValues[senseCount++] = 0;
  return true;
}

bool worldAddAction(uint16_t id) {
  if (actionCount == actionCap || (actionCount && actionIds[actionCount - 1] >= id)) return false;
  actionIds[actionCount] = id;
  actionStatuses[actionCount++] = instinct::SUCCESS;
  return true;
}

void worldSetSense(uint16_t id, int16_t value) {
  const uint16_t i = indexOf(senseIds, senseCount, id);
  if (i < senseCount) senseValues[i] = value;
}

void worldSetAction(uint16_t id, instinct::Status status) {
  const uint16_t i = indexOf(actionIds, actionCount, id);
  if (i < actionCount) actionStatuses[i] = status;
}

int16_t worldSense(uint16_t id) {
  const uint16_t i = indexOf(senseIds, senseCount, id);
  return i < senseCount ? senseValues[i] : 0;
}

instinct::Status worldAction(uint16_t id) {
  const uint16_t i = indexOf(actionIds, actionCount, id);
  return i < actionCount ? actionStatuses[i] : instinct::SUCCESS;
}

instinct::Env worldEnv() {
  instinct::Env env;
  // The gates have the callbacks' calling convention (see above).
  env.readSense = reinterpret_cast<int16_t (*)(void*, uint16_t)>(&fwReadSenseGate);
  env.executeAction = reinterpret_cast<instinct::Status (*)(void*, uint16_t, int16_t, bool)>(&fwExecuteActionGate);
  return env;
}

const instinct::Monitor* worldMonitor() {
  static const instinct::Monitor kMonitor = {
      nullptr, reinterpret_cast<void (*)(void*, const instinct::MonitorEvent&)>(&fwOnEventGate)};
  return &kMonitor;
}

void traceFlush() {
  for (uint8_t i = 0; i < recordCount; ++i) printRecord(buffer.records[i]);
  recordCount = 0;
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

char* lineBuffer() { return buffer.line; }

}  // namespace fw
