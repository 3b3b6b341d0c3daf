#include "fw/memory.h"

#include <avr/io.h>

extern "C" {
// From the AVR Libc linker scripts: the first byte after .data and .bss.
extern uint8_t __heap_start;
// Runs before .data is copied and .bss cleared (.init4), with SP already at
// RAMEND and nothing on the stack: painting up to RAMEND is safe here.
void fwPaintRam() __attribute__((naked, used, section(".init3")));
}

void fwPaintRam() {
  for (uint8_t* p = &__heap_start; p <= reinterpret_cast<uint8_t*>(RAMEND); ++p) *p = fw::kPaint;
}

namespace fw {

uint8_t* planMemory(size_t bytes) {
  uint8_t* const base = &__heap_start;
  const uint8_t* const sp = reinterpret_cast<const uint8_t*>(SP);
  const size_t room = static_cast<size_t>(sp - base);
  if (room < kStackReserve || bytes > room - kStackReserve) return nullptr;
  return base;
}

uint8_t* reservePlanMemory(void*, size_t bytes) { return planMemory(bytes); }

}  // namespace fw
