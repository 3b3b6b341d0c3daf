// The fields of each element kind, in the order of its `A` command (SPEC §11)
// — which is also the byte order of its record (plan.h), parent aside. One
// table drives the parser's range checks, the record writer and the reader.
#pragma once
#include "port.h"
#include "types.h"

namespace instinct {

// Field type letters.
//  i own ID (1..MAX)        p parent reference (0..MAX)   r child reference (0..MAX)
//  n unsigned, ID width     c comparator (0..255)         b flag (0 or 1)
//  u unsigned 16-bit        s signed 16-bit
constexpr uint8_t kMaxFields = 12;

namespace detail {
// Each kind's field types, in kind order; constant expressions, so that
// tables derived from them (loadLine's on AVR) are made at compile time.
constexpr char kFieldsA[] INSTINCT_FLASH = "ins";
constexpr char kFieldsP[] INSTINCT_FLASH = "i";
constexpr char kFieldsC[] INSTINCT_FLASH = "ib";
constexpr char kFieldsE[] INSTINCT_FLASH = "iprnnncsnn";
constexpr char kFieldsL[] INSTINCT_FLASH = "iprn";
constexpr char kFieldsD[] INSTINCT_FLASH = "irnuncsssnnn";
}  // namespace detail

inline const char* fieldSpec(Kind k) {
  // By table, in kind order: one read where a switch took 27 cycles on AVR.
  static const char* const kSpecs[kKinds] INSTINCT_FLASH = {detail::kFieldsA, detail::kFieldsP, detail::kFieldsC,
                                                            detail::kFieldsE, detail::kFieldsL, detail::kFieldsD};
  return static_cast<const char*>(flashPointer(kSpecs + kindIndex(k)));
}

// Inline: a few compares, where its call took 50 cycles on AVR.
template <class Id>
__attribute__((always_inline)) constexpr uint8_t fieldWidth(char type) {
  return type == 'c' || type == 'b' ? 1 : type == 'u' || type == 's' ? 2 : sizeof(Id);
}

// Element fields in command order; f[0] is the element ID. Signed fields
// hold their two's-complement bit pattern.
struct ElementFields {
  Kind kind;
  uint8_t n;
  uint16_t f[kMaxFields];
};

}  // namespace instinct
