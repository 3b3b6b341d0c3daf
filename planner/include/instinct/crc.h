// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) over bytes read through a
// Mem policy, so an image is checked where it lives (RAM, flash, EEPROM).
// A nibble at a time from a 16-entry table in flash: 64 bytes of table
// instead of 1 KB, and about a quarter of the bitwise loop's time on AVR.
#pragma once
#include "port.h"

namespace instinct {

inline uint32_t crc32Nibble(uint8_t i) {
  static const uint32_t kTable[16] INSTINCT_FLASH = {
      0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
      0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu, 0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
  const uint8_t* p = reinterpret_cast<const uint8_t*>(kTable + i);
  return static_cast<uint32_t>(flashByte(p)) | static_cast<uint32_t>(flashByte(p + 1)) << 8 |
         static_cast<uint32_t>(flashByte(p + 2)) << 16 | static_cast<uint32_t>(flashByte(p + 3)) << 24;
}

// Feeds one byte; start from kCrc32Start and finish with crc32Final.
constexpr uint32_t kCrc32Start = 0xFFFFFFFFu;
inline uint32_t crc32Step(uint32_t crc, uint8_t byte) {
  crc ^= byte;
  crc = (crc >> 4) ^ crc32Nibble(static_cast<uint8_t>(crc & 15));
  return (crc >> 4) ^ crc32Nibble(static_cast<uint8_t>(crc & 15));
}
constexpr uint32_t crc32Final(uint32_t crc) { return ~crc; }

// The CRC-32 of n bytes at p, in Mem's address space.
template <class Mem>
uint32_t crc32Of(const uint8_t* p, size_t n) {
  uint32_t crc = kCrc32Start;
  for (size_t i = 0; i < n; ++i) crc = crc32Step(crc, Mem::u8(p + i));
  return crc32Final(crc);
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
