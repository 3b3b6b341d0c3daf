// Vocabulary of the core: statuses, element kinds, events, ID widths and the
// byte-exact field types that plan records are made of.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "config.h"

namespace instinct {

// SPEC §2. The two low bits are the status; an action may set higher bits.
using Status = uint8_t;
constexpr Status FAIL = 0;
constexpr Status SUCCESS = 1;
constexpr Status IN_PROGRESS = 2;
constexpr Status ERROR = 3;
constexpr uint8_t kStatusMask = 3;
constexpr uint8_t statusOf(Status r) { return static_cast<uint8_t>(r & kStatusMask); }
constexpr Status withStatus(Status r, uint8_t s) {
  return static_cast<Status>((r & ~kStatusMask) | s);
}

// Element kinds, in the order of the global element numbering used for
// runtime arrays: children (A, AP, C) come first so a child handle is an
// index into that prefix.
enum class Kind : uint8_t {
  Action = 0,
  ActionPattern = 1,
  Competence = 2,
  CompetenceElement = 3,
  ActionPatternElement = 4,
  Drive = 5,
};
constexpr uint8_t kKinds = 6;
constexpr uint8_t kindIndex(Kind k) { return static_cast<uint8_t>(k); }

// SPEC §10, in the order of the `M` command flags.
enum class Event : uint8_t {
  Executed = 0,
  Success = 1,
  InProgress = 2,
  Fail = 3,
  Error = 4,
  Sense = 5,
};
constexpr uint8_t kEvents = 6;
constexpr uint8_t eventBit(Event e) { return static_cast<uint8_t>(1u << static_cast<uint8_t>(e)); }
constexpr uint8_t kAllEvents = 0x3F;

// SPEC §3 comparator codes; codes 6..255 load and take the bad-comparator path.
constexpr uint8_t CMP_EQ = 0, CMP_NE = 1, CMP_GT = 2, CMP_LT = 3, CMP_TR = 4, CMP_FL = 5;

// A if c, else B: the core's one type switch (no <type_traits> on AVR).
template <bool c, class A, class B>
struct Pick {
  using type = A;
};
template <class A, class B>
struct Pick<false, A, B> {
  using type = B;
};

enum class DriveStatus : uint8_t { NotRunning = 0, Running = 1, Interrupted = 2 };

enum class CEState : uint8_t {
  NotTested = 0,
  Succeeded = 1,
  InProgress = 2,
  Failed = 3,
  Errored = 4,
  NotReleased = 5,
};

enum class APEState : uint8_t { NotTested = 0, Succeeded = 1 };

template <class Id>
struct IdTraits;
template <>
struct IdTraits<uint8_t> {
  static constexpr uint8_t kMax = 0xFF;
  static constexpr uint8_t kBits = 8;
};
template <>
struct IdTraits<uint16_t> {
  static constexpr uint16_t kMax = 0xFFFF;
  static constexpr uint8_t kBits = 16;
};

// Plan record fields are byte arrays: alignment 1, no padding, little-endian,
// the same bytes on every compiler. Read them through a Mem policy.
struct F8 {
  uint8_t b[1];
};
struct F16 {
  uint8_t b[2];
};
template <class Id>
struct FieldFor;
template <>
struct FieldFor<uint8_t> {
  using type = F8;
};
template <>
struct FieldFor<uint16_t> {
  using type = F16;
};
template <class Id>
using FId = typename FieldFor<Id>::type;

template <class Mem>
inline uint8_t rd(const F8& f) {
  return Mem::u8(f.b);
}
template <class Mem>
inline uint16_t rd(const F16& f) {
  return Mem::u16(f.b);
}
inline void wr(F8& f, uint16_t v) { f.b[0] = static_cast<uint8_t>(v); }
inline void wr(F16& f, uint16_t v) {
  f.b[0] = static_cast<uint8_t>(v);
  f.b[1] = static_cast<uint8_t>(v >> 8);
}

// Per-kind element counts; also the `R I` reservation. Indexed by Kind.
template <class Id>
struct Counts {
  Id n[kKinds];
  Id& operator[](Kind k) { return n[kindIndex(k)]; }
  Id operator[](Kind k) const { return n[kindIndex(k)]; }
};

}  // namespace instinct
