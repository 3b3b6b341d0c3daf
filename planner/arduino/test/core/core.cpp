// The stand-in core's code (see Arduino.h): enough to link a sketch and to
// run it, nothing of the real core's pin tables, PWM or interrupt-driven
// serial buffers.
#include "Arduino.h"

namespace {

volatile unsigned long timer0Overflows = 0;
// Pins as plain memory: a sketch's reads and writes stay in the program
// (the compiler cannot drop them) without the variants' port tables.
volatile uint8_t pinLevels[70];

// 16 MHz / 64 / 256: Timer0 overflows every 1024 us, as in the real core.
constexpr unsigned long kMicrosPerOverflow = 64UL * 256UL / (F_CPU / 1000000UL);

}  // namespace

ISR(TIMER0_OVF_vect) { timer0Overflows = timer0Overflows + 1; }

extern "C" {

void init(void) {
  TCCR0B = _BV(CS01) | _BV(CS00);  // clock / 64
  TIMSK0 = _BV(TOIE0);
  sei();
}

unsigned long micros(void) {
  const uint8_t s = SREG;
  cli();
  const unsigned long n = timer0Overflows;
  SREG = s;
  return n * kMicrosPerOverflow;
}

unsigned long millis(void) { return micros() / 1000UL; }

void delay(unsigned long ms) {
  const unsigned long start = micros();
  while (micros() - start < ms * 1000UL) {
  }
}

void delayMicroseconds(unsigned int us) {
  while (us--) __builtin_avr_delay_cycles(F_CPU / 1000000UL);
}

void pinMode(uint8_t pin, uint8_t mode) {
  if (pin < sizeof pinLevels && mode == INPUT_PULLUP) pinLevels[pin] = HIGH;
}
void digitalWrite(uint8_t pin, uint8_t val) {
  if (pin < sizeof pinLevels) pinLevels[pin] = val ? HIGH : LOW;
}
int digitalRead(uint8_t pin) { return pin < sizeof pinLevels ? pinLevels[pin] : LOW; }
int analogRead(uint8_t pin) { return pin < sizeof pinLevels ? pinLevels[pin] * 4 : 0; }
void analogWrite(uint8_t pin, int val) {
  if (pin < sizeof pinLevels) pinLevels[pin] = static_cast<uint8_t>(val);
}

}  // extern "C"

uint16_t makeWord(uint16_t w) { return w; }
uint16_t makeWord(byte h, byte l) { return static_cast<uint16_t>((h << 8) | l); }

// --- Print ---------------------------------------------------------------------

size_t Print::write(const uint8_t* buffer, size_t size) {
  size_t n = 0;
  while (size--) n += write(*buffer++);
  return n;
}
size_t Print::print(const __FlashStringHelper* s) {
  const char* p = reinterpret_cast<const char*>(s);
  size_t n = 0;
  for (char c; (c = static_cast<char>(pgm_read_byte(p))) != 0; ++p) n += write(static_cast<uint8_t>(c));
  return n;
}
size_t Print::print(const char* s) { return write(s); }
size_t Print::print(char c) { return write(static_cast<uint8_t>(c)); }
size_t Print::print(unsigned long v, int base) {
  char digits[33];
  uint8_t k = 0;
  if (base < 2) base = 10;
  do {
    const uint8_t d = static_cast<uint8_t>(v % static_cast<unsigned long>(base));
    digits[k++] = static_cast<char>(d < 10 ? '0' + d : 'A' + d - 10);
    v /= static_cast<unsigned long>(base);
  } while (v);
  size_t n = 0;
  while (k) n += write(static_cast<uint8_t>(digits[--k]));
  return n;
}
size_t Print::print(long v, int base) {
  if (v < 0 && base == DEC) return write('-') + print(0UL - static_cast<unsigned long>(v), base);
  return print(static_cast<unsigned long>(v), base);
}
size_t Print::print(int v, int base) { return print(static_cast<long>(v), base); }
size_t Print::print(unsigned int v, int base) { return print(static_cast<unsigned long>(v), base); }
size_t Print::println(void) { return write('\r') + write('\n'); }
size_t Print::println(const __FlashStringHelper* s) { return print(s) + println(); }
size_t Print::println(const char* s) { return print(s) + println(); }
size_t Print::println(char c) { return print(c) + println(); }
size_t Print::println(int v, int base) { return print(v, base) + println(); }
size_t Print::println(unsigned int v, int base) { return print(v, base) + println(); }
size_t Print::println(long v, int base) { return print(v, base) + println(); }
size_t Print::println(unsigned long v, int base) { return print(v, base) + println(); }

// --- Serial: USART0, polled ------------------------------------------------------

void HardwareSerial::begin(unsigned long baud) {
  const uint16_t ubrr = static_cast<uint16_t>((F_CPU / 8UL / baud - 1UL) / 2UL);
  UBRR0H = static_cast<uint8_t>(ubrr >> 8);
  UBRR0L = static_cast<uint8_t>(ubrr);
  UCSR0B = _BV(RXEN0) | _BV(TXEN0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
}
int HardwareSerial::available() { return (UCSR0A & _BV(RXC0)) ? 1 : 0; }
int HardwareSerial::read() { return (UCSR0A & _BV(RXC0)) ? UDR0 : -1; }
int HardwareSerial::peek() { return -1; }  // a one-byte hardware buffer cannot be peeked without reading it
size_t HardwareSerial::write(uint8_t c) {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  UDR0 = c;
  return 1;
}

HardwareSerial Serial;

// The core's main(), as the real one: init, setup once, loop for ever.
int main(void) {
  init();
  setup();
  for (;;) loop();
}
