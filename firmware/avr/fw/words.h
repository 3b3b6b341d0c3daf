// Reading the words of a line the host sent: what the bench, the robot and
// its scenario board all parse, in one place.
#pragma once
#include <avr/pgmspace.h>
#include <stdint.h>

namespace fw {

// The next decimal number (optional '-') after spaces; false when there is none.
inline bool number(const char*& p, int32_t& v) {
  while (*p == ' ') ++p;
  const bool negative = *p == '-';
  if (negative) ++p;
  if (*p < '0' || *p > '9') return false;
  uint32_t u = 0;
  while (*p >= '0' && *p <= '9') u = u * 10u + static_cast<uint8_t>(*p++ - '0');
  v = negative ? -static_cast<int32_t>(u) : static_cast<int32_t>(u);
  return true;
}

// Whether text starts with the flash string word, followed by a space or its end.
inline bool isWord(const char* text, const char* word) {
  while (pgm_read_byte(word))
    if (*text++ != static_cast<char>(pgm_read_byte(word++))) return false;
  return *text == ' ' || *text == '\0';
}

}  // namespace fw
