#include "fw/serial.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>

namespace fw {

void serialBegin() {
  UBRR0H = 0;
  UBRR0L = 0;  // F_CPU / (8 * (0 + 1)) = 2 Mbaud at 16 MHz with U2X
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8 data bits, no parity, 1 stop bit
  UCSR0B = _BV(TXEN0) | _BV(RXEN0);
}

void put(char c) {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  UDR0 = static_cast<uint8_t>(c);
}

int16_t getLine(char* buf, uint8_t cap) {
  uint8_t n = 0;
  bool tooLong = false;
  for (;;) {
    while (!(UCSR0A & _BV(RXC0))) {
    }
    const char c = static_cast<char>(UDR0);
    if (c == '\n') break;
    if (c == '\r') continue;
    if (n + 1 < cap)
      buf[n++] = c;
    else
      tooLong = true;
  }
  buf[n] = '\0';
  return tooLong ? -1 : n;
}

void putFlash(const char* text) {
  for (;;) {
    const char c = static_cast<char>(pgm_read_byte(text++));
    if (!c) return;
    put(c);
  }
}

void putUnsigned(uint32_t v) {
  char digits[10];
  uint8_t n = 0;
  // 16-bit division where it suffices: most numbers in a trace are small.
  while (v > 0xFFFFu) {
    digits[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  }
  uint16_t w = static_cast<uint16_t>(v);
  do {
    digits[n++] = static_cast<char>('0' + w % 10u);
    w = static_cast<uint16_t>(w / 10u);
  } while (w);
  while (n) put(digits[--n]);
}

void putSigned(int32_t v) {
  if (v < 0) {
    put('-');
    putUnsigned(static_cast<uint32_t>(-(v + 1)) + 1u);  // no overflow at INT32_MIN
  } else {
    putUnsigned(static_cast<uint32_t>(v));
  }
}

void halt() {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  // Idle sleep keeps the USART clocked, so the byte in the shift register
  // still goes out on a real board.
  cli();
  set_sleep_mode(SLEEP_MODE_IDLE);
  sleep_enable();
  for (;;) sleep_cpu();
}

}  // namespace fw
