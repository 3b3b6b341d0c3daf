// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) over bytes read through a
// Mem policy, so an image is checked where it lives (RAM, flash, EEPROM).
// A byte at a time from two 16-entry tables in flash (128 bytes instead of
// the byte table's 1 KB): the CRC is linear, so the byte table's entry for x
// is the low table's for x's low nibble XOR the high table's for its high
// nibble. A nibble at a time cost two 32-bit shifts by 4 a byte on AVR (R5
// Plan6 image attach: 136k -> 78k cycles, +80 bytes of flash).
#pragma once
#include "port.h"

namespace instinct {

namespace detail {
// The byte table's entries 0..15, then 0x00, 0x10, ... 0xF0, each as its
// four bytes, lowest first; in an inline function, so a program holds one
// copy.
inline const uint8_t* crc32Tables() {
  static const uint8_t kTables[128] INSTINCT_FLASH = {
      0x00, 0x00, 0x00, 0x00, 0x96, 0x30, 0x07, 0x77, 0x2C, 0x61, 0x0E, 0xEE, 0xBA, 0x51, 0x09, 0x99,
      0x19, 0xC4, 0x6D, 0x07, 0x8F, 0xF4, 0x6A, 0x70, 0x35, 0xA5, 0x63, 0xE9, 0xA3, 0x95, 0x64, 0x9E,
      0x32, 0x88, 0xDB, 0x0E, 0xA4, 0xB8, 0xDC, 0x79, 0x1E, 0xE9, 0xD5, 0xE0, 0x88, 0xD9, 0xD2, 0x97,
      0x2B, 0x4C, 0xB6, 0x09, 0xBD, 0x7C, 0xB1, 0x7E, 0x07, 0x2D, 0xB8, 0xE7, 0x91, 0x1D, 0xBF, 0x90,
      0x00, 0x00, 0x00, 0x00, 0x64, 0x10, 0xB7, 0x1D, 0xC8, 0x20, 0x6E, 0x3B, 0xAC, 0x30, 0xD9, 0x26,
      0x90, 0x41, 0xDC, 0x76, 0xF4, 0x51, 0x6B, 0x6B, 0x58, 0x61, 0xB2, 0x4D, 0x3C, 0x71, 0x05, 0x50,
      0x20, 0x83, 0xB8, 0xED, 0x44, 0x93, 0x0F, 0xF0, 0xE8, 0xA3, 0xD6, 0xD6, 0x8C, 0xB3, 0x61, 0xCB,
      0xB0, 0xC2, 0x64, 0x9B, 0xD4, 0xD2, 0xD3, 0x86, 0x78, 0xE2, 0x0A, 0xA0, 0x1C, 0xF2, 0xBD, 0xBD};
  return kTables;
}
}  // namespace detail

constexpr uint32_t crc32Final(uint32_t crc) { return ~crc; }

// The CRC-32 of n bytes at p, in Mem's address space. The CRC is kept as
// four bytes (c0 lowest): shifting it by 8 is then renaming them, and each
// table entry is XORed in a byte at a time as it is read.
template <class Mem>
uint32_t crc32Of(const uint8_t* p, size_t n) {
  uint8_t c0 = 0xFF, c1 = 0xFF, c2 = 0xFF, c3 = 0xFF;
  const uint8_t* const low = detail::crc32Tables();
  const uint8_t* const high = low + 64;
  for (const uint8_t* const end = p + n; p != end; ++p) {
    const uint8_t x = static_cast<uint8_t>(c0 ^ Mem::u8(p));
    const uint8_t* const l = low + static_cast<uint8_t>((x & 15u) << 2);
    const uint8_t* const h = high + static_cast<uint8_t>((x & 0xF0u) >> 2);
    c0 = static_cast<uint8_t>(c1 ^ flashByte(l) ^ flashByte(h));
    c1 = static_cast<uint8_t>(c2 ^ flashByte(l + 1) ^ flashByte(h + 1));
    c2 = static_cast<uint8_t>(c3 ^ flashByte(l + 2) ^ flashByte(h + 2));
    c3 = static_cast<uint8_t>(flashByte(l + 3) ^ flashByte(h + 3));
  }
  return crc32Final(static_cast<uint32_t>(c0) | static_cast<uint32_t>(c1) << 8 | static_cast<uint32_t>(c2) << 16 |
                    static_cast<uint32_t>(c3) << 24);
}

// A CRC as the image and the store keep it: four bytes, little-endian, at p.
template <class Mem>
uint32_t storedCrc32(const uint8_t* p) {
  uint32_t crc = 0;
  for (uint8_t i = 4; i--;) crc = crc << 8 | Mem::u8(p + i);
  return crc;
}
inline void storeCrc32(uint8_t* p, uint32_t crc) {
  for (uint8_t i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(crc >> (8 * i));
}
// Whether the n bytes at p are followed by their CRC.
template <class Mem>
bool crc32Follows(const uint8_t* p, size_t n) {
  return crc32Of<Mem>(p, n) == storedCrc32<Mem>(p + n);
}

}  // namespace instinct
