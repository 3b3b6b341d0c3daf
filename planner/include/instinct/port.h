// The port layer: the only place that knows where a plan's bytes live.
// The engine reads every plan byte through a Mem policy, so one engine runs a
// plan in RAM, in flash (PROGMEM) or in EEPROM. Multi-byte fields are stored
// little-endian, so an image built on the host runs unchanged on AVR.
#pragma once
#include <stdint.h>

#if defined(__AVR__)
#include <avr/eeprom.h>
#include <avr/pgmspace.h>
#endif

namespace instinct {

// a * b for two bytes. On AVR one MUL: with a constant b, -Os would shift
// in a loop instead (16 cycles for a 16-byte drive record).
inline uint16_t mulU8(uint8_t a, uint8_t b) {
#if defined(__AVR__)
  uint16_t r;
  __asm__("mul %1, %2\n\tmov %A0, r0\n\tmov %B0, r1\n\tclr r1" : "=r"(r) : "r"(a), "r"(b) : "r0");
  return r;
#else
  return static_cast<uint16_t>(a * b);
#endif
}

// The value v, which the compiler may no longer assume it knows: what it
// derived from v before is worked out again after. On AVR this keeps a value
// derived cheaply from v (an address, a mask) out of the callee-saved
// registers across a callback: each of those costs a push and a pop per call.
// An empty asm emits nothing.
template <class T>
__attribute__((always_inline)) inline T opaque(T v) {
#if defined(__AVR__)
  __asm__("" : "+r"(v));
#endif
  return v;
}

// Plan bytes in ordinary data memory.
struct RamMem {
  static uint8_t u8(const uint8_t* p) { return *p; }
  static uint16_t u16(const uint8_t* p) {
#if defined(__AVR__)
    return *reinterpret_cast<const uint16_t*>(p);  // AVR: little-endian, no alignment
#else
    return static_cast<uint16_t>(p[0] | (p[1] << 8));
#endif
  }
};

// Whether Mem is RamMem: the hand-written AVR paths read the plan with ld.
template <class Mem>
struct IsRamMem {
  static constexpr bool value = false;
};
template <>
struct IsRamMem<RamMem> {
  static constexpr bool value = true;
};

// Hand-written AVR assembly for the hottest loops of the plan cycle (8-bit
// IDs, plan in RAM); 0 keeps the C++, which is the reference everywhere.
#ifndef INSTINCT_AVR_ASM
#define INSTINCT_AVR_ASM 1
#endif

#if defined(__AVR__)
// Plan bytes in program memory (an image declared PROGMEM).
struct PgmMem {
  static uint8_t u8(const uint8_t* p) { return pgm_read_byte(p); }
  static uint16_t u16(const uint8_t* p) { return pgm_read_word(p); }
};
// Plan bytes in EEPROM (an image declared EEMEM); p is an EEPROM address.
struct EepromMem {
  static uint8_t u8(const uint8_t* p) { return eeprom_read_byte(p); }
  static uint16_t u16(const uint8_t* p) {
    return eeprom_read_word(reinterpret_cast<const uint16_t*>(p));
  }
};
#else
// On the host, flash and EEPROM are simulated by ordinary memory.
using PgmMem = RamMem;
using EepromMem = RamMem;
#endif

}  // namespace instinct

// Constant tables of the core live in flash on AVR (PROGMEM), so they cost
// no RAM; flashByte reads one byte of such a table.
#if defined(__AVR__)
#define INSTINCT_FLASH PROGMEM
namespace instinct {
inline uint8_t flashByte(const void* p) { return pgm_read_byte(p); }
// A pointer held in a flash table (16 bits on AVR).
inline const void* flashPointer(const void* p) { return reinterpret_cast<const void*>(pgm_read_word(p)); }
}  // namespace instinct
#else
#define INSTINCT_FLASH
namespace instinct {
inline uint8_t flashByte(const void* p) { return *static_cast<const uint8_t*>(p); }
inline const void* flashPointer(const void* p) { return *static_cast<const void* const*>(p); }
}  // namespace instinct
#endif

namespace instinct {
// Bit i & 7 of a byte, by table: a variable shift is a loop on AVR.
__attribute__((always_inline)) inline uint8_t bitOf(uint16_t i) {
  static const uint8_t kBit[8] INSTINCT_FLASH = {1, 2, 4, 8, 16, 32, 64, 128};
  return flashByte(kBit + (i & 7));
}
// The byte that holds bit i: 8-bit shifts spelled out, since promoted to
// int -Os shifts in a loop.
__attribute__((always_inline)) inline uint8_t byteOfBit(uint8_t i) {
  return static_cast<uint8_t>(static_cast<uint8_t>(i >> 1) >> 2);
}
__attribute__((always_inline)) inline uint16_t byteOfBit(uint16_t i) { return static_cast<uint16_t>(i >> 3); }
// The byte that holds nibble i.
__attribute__((always_inline)) inline uint8_t byteOfNibble(uint8_t i) { return static_cast<uint8_t>(i >> 1); }
__attribute__((always_inline)) inline uint16_t byteOfNibble(uint16_t i) { return static_cast<uint16_t>(i >> 1); }

// ++ on the 16-bit counter at p (as laid out in memory), wrapping. On AVR a
// byte at a time: the high byte is touched once in 256 counts, where a 16-bit
// increment loads and stores both bytes every time.
__attribute__((always_inline)) inline void bump16(uint8_t* p) {
#if defined(__AVR__)
  if (++p[0] == 0) ++p[1];  // little-endian
#else
  uint16_t v;
  __builtin_memcpy(&v, p, sizeof v);
  v = static_cast<uint16_t>(v + 1);
  __builtin_memcpy(p, &v, sizeof v);
#endif
}
}  // namespace instinct
