// The plan store firmware: the two-slot store (instinct/store.h) on the
// part's real EEPROM, through AVR Libc's eeprom_update_byte, so that the
// harness can cut the power at any byte of an upload and boot again.
//
// At boot it loads the newest valid slot and says `!b SLOT PLAN_ID REPORTED`
// (SLOT -1: no plan; REPORTED: slots refused as corrupt or interrupted).
// Then, line by line from USART0:
//   !u BYTES CUT   start an upload of BYTES; after CUT EEPROM writes (0: never)
//                  the power is gone: the firmware stops dead, mid-upload
//   !d HEX...      the image's next bytes
//   !c             commit: `!c 1` once the image checked and is the newest
//   !e             end
#include <avr/eeprom.h>
#include <avr/io.h>

#include <instinct/store.h>

#include "fw/serial.h"

namespace {

using Id = uint8_t;

// EEPROM as the store's storage: the pointer is an EEPROM address.
struct Eeprom {
  using Mem = instinct::EepromMem;
  uint16_t writes = 0;
  uint16_t cutAfter = 0;  // 0: no power cut
  void write(uint8_t* at, uint8_t v) {
    if (cutAfter && writes == cutAfter) {
      eeprom_busy_wait();  // the last write is done; the next never starts
      fw::halt();
    }
    ++writes;
    eeprom_update_byte(at, v);
  }
};

constexpr uint16_t kSlotBytes = (E2END + 1) / 2;
Eeprom eeprom;
instinct::PlanStore<Id, Eeprom> store(eeprom, nullptr, kSlotBytes);
instinct::ImagePlanner<Id, instinct::EepromMem> planner{instinct::Env()};
uint8_t runtime[512];
uint8_t reported = 0;

void countProblem(void*, const instinct::Problem&) { ++reported; }

void boot() {
  instinct::ProblemSink sink;
  sink.onProblem = countProblem;
  const int8_t slot = store.newest(sink);
  bool ok = slot >= 0;
  if (ok) {
    const uint8_t s = static_cast<uint8_t>(slot);
    ok = planner.attach(store.image(s), store.length(s), runtime, sizeof runtime);
  }
  fw::put('!');
  fw::put('b');
  fw::space();
  fw::putSigned(ok ? slot : -1);
  fw::space();
  fw::putUnsigned(ok ? planner.planId() : 0);
  fw::space();
  fw::putUnsigned(reported);
  fw::newline();
}

bool number(const char*& p, uint32_t& v) {
  while (*p == ' ') ++p;
  if (*p < '0' || *p > '9') return false;
  v = 0;
  while (*p >= '0' && *p <= '9') v = v * 10u + static_cast<uint8_t>(*p++ - '0');
  return true;
}
uint8_t nibble(char c) { return static_cast<uint8_t>(c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10); }

}  // namespace

int main() {
  fw::serialBegin();
  boot();
  char line[112];
  uint16_t at = 0;
  for (;;) {
    if (fw::getLine(line, sizeof line) < 0 || line[0] != '!') continue;
    const char* p = line + 2;
    uint32_t a = 0, b = 0;
    switch (line[1]) {
      case 'u':
        if (number(p, a) && number(p, b)) {
          eeprom.writes = 0;
          eeprom.cutAfter = static_cast<uint16_t>(b);
          at = 0;
          fw::putFlash(store.begin(static_cast<uint16_t>(a)) ? PSTR("!u 1\n") : PSTR("!u 0\n"));
        }
        break;
      case 'd':
        while (*p == ' ') ++p;
        for (; p[0] && p[1]; p += 2) store.write(at++, static_cast<uint8_t>(nibble(p[0]) << 4 | nibble(p[1])));
        break;
      case 'c':
        fw::putFlash(store.commit() ? PSTR("!c 1\n") : PSTR("!c 0\n"));
        break;
      case 'e':
        fw::putFlash(PSTR("!e\n"));
        fw::halt();
      default: break;
    }
  }
}
