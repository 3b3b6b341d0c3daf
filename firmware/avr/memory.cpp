#include "fw/memory.h"

#include <avr/io.h>

#include "fw/protocol.h"

extern "C" {
// From the AVR Libc linker scripts: the first byte after .data and .bss.
extern uint8_t __heap_start;
// Runs before .data is copied and .bss cleared (.init4), with SP already at
// RAMEND and nothing on the stack: painting up to RAMEND is safe here.
void fwPaintRam() __attribute__((naked, used, section(".init3")));
}

void fwPaintRam() {
  for (uint8_t* p = &__heap_start; p <= reinterpret_cast<uint8_t*>(RAMEND); ++p) *p = fwproto::kPaint;
}

namespace fw {

namespace {
uint8_t* next = &__heap_start;
uint8_t* planEnd = &__heap_start;
size_t requested = 0;
}

size_t freeBytes() {
  const uintptr_t budget = RAMEND + 1 - kStackBudget, sp = SP - kStackMargin;
  const uintptr_t limit = sp < budget ? sp : budget, at = reinterpret_cast<uintptr_t>(next);
  return limit > at ? limit - at : 0;
}

uint8_t* planMemory(size_t bytes) {
  requested = bytes;
  if (bytes > freeBytes()) return nullptr;
  planEnd = next + bytes;
  return next;
}

size_t lastRequest() { return requested; }

uint16_t memoryEnd() { return reinterpret_cast<uintptr_t>(planEnd > next ? planEnd : next); }

uint8_t* take(size_t bytes) {
  uint8_t* const p = planMemory(bytes);
  if (p) next += bytes;
  return p;
}

uint8_t* reservePlanMemory(void*, size_t bytes) { return planMemory(bytes); }

}  // namespace fw
