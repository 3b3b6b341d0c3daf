// Output of the firmware: USART0, 8N1, polled, no printf. Numbers are
// formatted here, in decimal, with no buffer beyond ten digits.
#pragma once
#include <stdint.h>

namespace fw {

// USART0 at 2 Mbaud (16 MHz, U2X): fast enough that a long trace does not
// dominate a simulation, and a real board can still receive it.
void serialBegin();
void put(char c);
// A string in flash (PSTR / PROGMEM).
void putFlash(const char* text);
void putUnsigned(uint32_t v);
void putSigned(int32_t v);
inline void space() { put(' '); }
inline void newline() { put('\n'); }

// Waits for the last byte to leave, then sleeps with interrupts off: the end
// of the program (simavr stops there).
[[noreturn]] void halt();

}  // namespace fw
