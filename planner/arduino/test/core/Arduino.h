// A minimal stand-in for the Arduino AVR core's Arduino.h (1.8.x), for the
// test that builds the library's examples as the Arduino IDE would when the
// real core is not installed (it is not on CI, and nothing is downloaded).
//
// It keeps what matters to a library compiled beside it: the same system
// headers, the same macros (function-like bit(), min(), max(), abs(),
// round(), word()... which collide with ordinary C++ names), the same types
// (byte, boolean, word), the same declarations of the functions a sketch
// calls, Serial with Print's overloads, and F(). core.cpp implements them
// just enough to link and to run: main() calling setup() and loop(), a
// polled USART0, millis() from Timer0. Flash and RAM figures are therefore
// the sketch's and the library's with a core smaller than the real one
// (whose HardwareSerial alone adds about 1 KB of flash and 150 bytes of RAM).
#ifndef Arduino_h
#define Arduino_h

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HIGH 0x1
#define LOW 0x0
#define INPUT 0x0
#define OUTPUT 0x1
#define INPUT_PULLUP 0x2
#define PI 3.1415926535897932384626433832795
#define HALF_PI 1.5707963267948966192313216916398
#define TWO_PI 6.283185307179586476925286766559
#define DEG_TO_RAD 0.017453292519943295769236907684886
#define RAD_TO_DEG 57.295779513082320876798154814105
#define SERIAL 0x0
#define DISPLAY 0x1
#define LSBFIRST 0
#define MSBFIRST 1
#define CHANGE 1
#define FALLING 2
#define RISING 3
#define DEFAULT 1
#define EXTERNAL 0

// As the real core: avr-libc's stdlib.h has its own abs().
#ifdef abs
#undef abs
#endif
#define min(a, b) ((a) < (b) ? (a) : (b))
#define max(a, b) ((a) > (b) ? (a) : (b))
#define abs(x) ((x) > 0 ? (x) : -(x))
#define constrain(amt, low, high) ((amt) < (low) ? (low) : ((amt) > (high) ? (high) : (amt)))
#define round(x) ((x) >= 0 ? (long)((x) + 0.5) : (long)((x)-0.5))
#define radians(deg) ((deg)*DEG_TO_RAD)
#define degrees(rad) ((rad)*RAD_TO_DEG)
#define sq(x) ((x) * (x))
#define interrupts() sei()
#define noInterrupts() cli()
#define lowByte(w) ((uint8_t)((w)&0xff))
#define highByte(w) ((uint8_t)((w) >> 8))
#define bitRead(value, bit) (((value) >> (bit)) & 0x01)
#define bitSet(value, bit) ((value) |= (1UL << (bit)))
#define bitClear(value, bit) ((value) &= ~(1UL << (bit)))
#define bitWrite(value, bit, bitvalue) ((bitvalue) ? bitSet(value, bit) : bitClear(value, bit))
#define bit(b) (1UL << (b))

typedef unsigned int word;
typedef bool boolean;
typedef uint8_t byte;

void init(void);
void pinMode(uint8_t pin, uint8_t mode);
void digitalWrite(uint8_t pin, uint8_t val);
int digitalRead(uint8_t pin);
int analogRead(uint8_t pin);
void analogWrite(uint8_t pin, int val);
unsigned long millis(void);
unsigned long micros(void);
void delay(unsigned long ms);
void delayMicroseconds(unsigned int us);

void setup(void);
void loop(void);

#ifdef __cplusplus
}  // extern "C"
#endif

#ifdef __cplusplus
uint16_t makeWord(uint16_t w);
uint16_t makeWord(byte h, byte l);
#define word(...) makeWord(__VA_ARGS__)

// Analog pins as the variants number them (Uno: 14..19, Mega: 54..69).
#if defined(__AVR_ATmega2560__) || defined(__AVR_ATmega1280__)
#define PIN_A0 (54)
#else
#define PIN_A0 (14)
#endif
static const uint8_t A0 = PIN_A0;
static const uint8_t A1 = PIN_A0 + 1;
static const uint8_t A2 = PIN_A0 + 2;
static const uint8_t A3 = PIN_A0 + 3;
#define LED_BUILTIN 13

class __FlashStringHelper;
#define F(string_literal) (reinterpret_cast<const __FlashStringHelper*>(PSTR(string_literal)))

#define DEC 10
#define HEX 16

// Print and Stream as the core declares the parts a sketch uses.
class Print {
 public:
  virtual size_t write(uint8_t) = 0;
  virtual size_t write(const uint8_t* buffer, size_t size);
  size_t write(const char* buffer, size_t size) { return write(reinterpret_cast<const uint8_t*>(buffer), size); }
  size_t write(const char* str) { return str ? write(str, strlen(str)) : 0; }
  size_t print(const __FlashStringHelper*);
  size_t print(const char*);
  size_t print(char);
  size_t print(int, int = DEC);
  size_t print(unsigned int, int = DEC);
  size_t print(long, int = DEC);
  size_t print(unsigned long, int = DEC);
  size_t println(const __FlashStringHelper*);
  size_t println(const char*);
  size_t println(char);
  size_t println(int, int = DEC);
  size_t println(unsigned int, int = DEC);
  size_t println(long, int = DEC);
  size_t println(unsigned long, int = DEC);
  size_t println(void);
};

class Stream : public Print {
 public:
  virtual int available() = 0;
  virtual int read() = 0;
  virtual int peek() = 0;
};

class HardwareSerial : public Stream {
 public:
  void begin(unsigned long baud);
  int available() override;
  int read() override;
  int peek() override;
  size_t write(uint8_t) override;
  using Print::write;
  explicit operator bool() { return true; }
};
extern HardwareSerial Serial;
#endif  // __cplusplus

#endif  // Arduino_h
