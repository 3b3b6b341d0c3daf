// The firmware's link to the host: USART0, 8N1, polled, no printf. Numbers
// are formatted here, in decimal, with no buffer beyond ten digits. Lines
// come in the same way, as the R5 robot received its plan.
#pragma once
#include <stdint.h>

namespace fw {

// USART0 at 2 Mbaud (16 MHz, U2X), receiver and transmitter on: fast enough
// that a long trace does not dominate a simulation, and a real board can
// still keep up.
void serialBegin();
void put(char c);
// A string in flash (PSTR / PROGMEM).
void putFlash(const char* text);
void putUnsigned(uint32_t v);
void putSigned(int32_t v);
inline void space() { put(' '); }
inline void newline() { put('\n'); }

// The next line from the host into buf (at most cap - 1 characters, then a
// '\0'; a CR before the '\n' is dropped). Returns its length, or -1 when it
// was longer than that (the rest of it is skipped).
int16_t getLine(char* buf, uint8_t cap);

// Waits for the last byte to leave, then sleeps with interrupts off: the end
// of the program (simavr stops there).
[[noreturn]] void halt();

}  // namespace fw
