// Runtime state: everything a plan cycle changes, kept apart from the plan so
// the plan can live in flash or be shared by many agents. The caller owns the
// memory; Runtime only lays its arrays out in buffers it is given.
//
// Two parts:
// - the linked state (drives, current elements, CE states, retries, ...),
//   sized by the plan's element counts and set to its initial values by
//   reset() whenever a plan is linked;
// - the persistent state (counters and monitor flags), sized by capacity
//   and indexed by a global element number (kind base + index): monitor
//   flags are set while the plan is built and survive linking.
// All structures are packed, so sizes are the same on every target.
#pragma once
#include "plan.h"

namespace instinct {

template <class Id>
struct __attribute__((packed)) DriveRt {
  uint16_t intervalCounter;
  Id priority;         // settable by the host between cycles (SPEC §11)
  Id runtimePriority;  // ramped by processTimers (SPEC §9)
  Id rampCounter;
  uint8_t flags;  // bits 0-1 DriveStatus, bit 2 releaser latched, bit 3 interval != 0
};

struct __attribute__((packed)) ElementCounters {
  uint16_t executions;
  uint16_t successes;
};

namespace rtbits {
constexpr uint8_t kDriveStatus = 0x03;
constexpr uint8_t kDriveLatched = 0x04;
constexpr uint8_t kDriveHasInterval = 0x08;  // set at reset: the frequency gate is skipped without it
constexpr uint8_t kDriveRamps = 0x10;        // set at reset: processTimers skips a drive with neither
constexpr uint8_t kDriveKept = kDriveHasInterval | kDriveRamps;  // what a change of status keeps
constexpr uint8_t kCEState = 0x07;  // in a CE's nibble
constexpr uint8_t kCELatched = 0x08;
}  // namespace rtbits

static_assert(sizeof(DriveRt<uint8_t>) == 6, "drive state, 8-bit IDs");
static_assert(sizeof(DriveRt<uint16_t>) == 9, "drive state, 16-bit IDs");
static_assert(sizeof(ElementCounters) == 4, "counters");

// Rounds a byte count up to a multiple of a (a power of two).
constexpr size_t alignUp(size_t n, size_t a) { return (n + a - 1) & ~(a - 1); }

// n bytes from p set to v, eight a pass: on AVR some 3 cycles a byte, where
// a loop of single stores to an end pointer took 7, and the counters' loop
// by index 8 (R I and every check clear hundreds of bytes: R5 Plan6 load
// 99,960 -> 96,079 cycles four a pass, 94,632 -> 93,321 eight).
__attribute__((noinline)) inline void fillBytes(uint8_t* p, size_t n, uint8_t v) {
  for (uint8_t r = static_cast<uint8_t>(n & 7); r; --r) *p++ = v;
  for (size_t q = n >> 3; q; --q, p += 8) p[0] = p[1] = p[2] = p[3] = p[4] = p[5] = p[6] = p[7] = v;
}

template <class Id>
struct Runtime {
  using G = Wide<Id>;

  DriveRt<Id>* drives = nullptr;
  Id* order = nullptr;  // drive indices by runtime priority, highest first, plan order on ties
  // Current child element + 1 of each node (0 = none): patterns, then
  // competences, in one array.
  Id* patternCurrent = nullptr;
  Id* competenceCurrent = nullptr;  // = patternCurrent + number of patterns
  Id* retry = nullptr;              // per CE
  uint8_t* ceFlags = nullptr;       // a nibble per CE: CEState, latched
  uint8_t* checkForComplete = nullptr;  // one bit per Action
#if INSTINCT_COUNTERS || INSTINCT_MONITOR
  G base[kKinds] = {};  // global number of each kind's first element
#endif
#if INSTINCT_COUNTERS
  ElementCounters* counters = nullptr;
  ElementCounters* kindCounters[kKinds] = {};  // counters + base[k]: one load on the hot path
#endif
#if INSTINCT_MONITOR
  uint8_t* monitorFlags = nullptr;  // six bits per element, packed
  uint8_t globalFlags = 0;
  G flaggedElements = 0;  // elements whose own flags are not all 0
#endif
  Id running = 0;  // index + 1 of the one RUNNING drive, 0 = none
  uint8_t orderDirty = 1;

  // --- sizes ---------------------------------------------------------------
  static size_t linkedBytes(const Counts<Id>& c) {
    return static_cast<size_t>(c[Kind::Drive]) * (sizeof(DriveRt<Id>) + sizeof(Id)) +
           (static_cast<size_t>(c[Kind::ActionPattern]) + c[Kind::Competence] + c[Kind::CompetenceElement]) * sizeof(Id) +
           (c[Kind::CompetenceElement] + 1u) / 2u + (c[Kind::Action] + 7u) / 8u;
  }
  static size_t total(const Counts<Id>& c) {
    size_t n = 0;
    for (uint8_t k = 0; k < kKinds; ++k) n += c.n[k];
    return n;
  }
  static size_t persistentBytes(const Counts<Id>& cap) {
    const size_t n = total(cap);
    (void)n;
    return 0
#if INSTINCT_COUNTERS
           + n * sizeof(ElementCounters)
#endif
#if INSTINCT_MONITOR
           + (n * 6 + 7) / 8
#endif
        ;
  }

  // --- layout --------------------------------------------------------------
  // The linked state for counts c in buf (linkedBytes(c) bytes, aligned for
  // Id): the ID arrays first, then the packed and byte arrays.
  void carveLinked(const Counts<Id>& c, uint8_t* buf) {
    order = reinterpret_cast<Id*>(buf);
    patternCurrent = order + c[Kind::Drive];
    competenceCurrent = patternCurrent + c[Kind::ActionPattern];
    retry = competenceCurrent + c[Kind::Competence];
    drives = reinterpret_cast<DriveRt<Id>*>(retry + c[Kind::CompetenceElement]);
    ceFlags = reinterpret_cast<uint8_t*>(drives + c[Kind::Drive]);
    checkForComplete = ceFlags + (c[Kind::CompetenceElement] + 1u) / 2u;
  }
  // Counters and monitor flags for capacities cap in buf (persistentBytes).
  void carvePersistent(const Counts<Id>& cap, uint8_t* buf) {
    (void)cap, (void)buf;  // both unused with counters and monitor compiled out
#if INSTINCT_COUNTERS || INSTINCT_MONITOR
    G at = 0;
    for (uint8_t k = 0; k < kKinds; ++k) {
      base[k] = at;
      at = static_cast<G>(at + cap.n[k]);
    }
#endif
#if INSTINCT_COUNTERS
    counters = reinterpret_cast<ElementCounters*>(buf);
    for (uint8_t k = 0; k < kKinds; ++k) kindCounters[k] = counters + base[k];
    // Zero from the start, so `D C` reads 0 before the first check.
    const size_t counterBytes = total(cap) * sizeof(ElementCounters);
    fillBytes(buf, counterBytes, 0);
    buf += counterBytes;
#endif
#if INSTINCT_MONITOR
    monitorFlags = buf;
    fillBytes(buf, (total(cap) * 6 + 7) / 8, 0);
    flaggedElements = 0;
#endif
  }

  // Every linked value to its initial state (SPEC §2) for the plan's counts.
  // countersZero: no plan cycle ran since carvePersistent cleared the
  // counters, so they are not cleared again (R5 Plan6 on AVR: 1.6k cycles
  // of the load).
  template <class Mem>
  void reset(const PlanView<Id, Mem>& plan, bool countersZero) {
    fillBytes(reinterpret_cast<uint8_t*>(order), linkedBytes(plan.count), 0);
    for (Id d = 0; d < plan.n(Kind::Drive); ++d) {
      drives[d].priority = drives[d].runtimePriority = static_cast<Id>(rd<Mem>(plan.drive(d)->priority));
      drives[d].flags = static_cast<uint8_t>((rd<Mem>(plan.drive(d)->interval) ? rtbits::kDriveHasInterval : 0) |
                                             (rd<Mem>(plan.drive(d)->rampInterval) ? rtbits::kDriveRamps : 0));
      order[d] = d;
    }
#if INSTINCT_COUNTERS
    // Every kind's at once, from the first kind's to the last element's:
    // the unused capacity between kinds holds 0s already (no element has
    // counted there since R I cleared it).
    if (!countersZero)
      fillBytes(reinterpret_cast<uint8_t*>(counters),
                (static_cast<size_t>(base[kKinds - 1]) + plan.count.n[kKinds - 1]) * sizeof(ElementCounters), 0);
#else
    (void)countersZero;
#endif
    running = 0;
    orderDirty = 1;
  }

  // --- access --------------------------------------------------------------
  // Constant shifts, as in Engine::setCEState: a variable shift is a loop on AVR.
  __attribute__((always_inline)) uint8_t ceNibble(Id ce) const {
    const uint8_t f = ceFlags[byteOfNibble(ce)];
    return static_cast<uint8_t>((ce & 1) ? f >> 4 : f & 0x0F);
  }
  CEState ceState(Id ce) const { return static_cast<CEState>(ceNibble(ce) & rtbits::kCEState); }
  bool ceLatched(Id ce) const { return ceNibble(ce) & rtbits::kCELatched; }
  DriveStatus driveStatus(Id d) const { return static_cast<DriveStatus>(drives[d].flags & rtbits::kDriveStatus); }
  bool checkForCompleteOf(Id a) const { return checkForComplete[byteOfBit(a)] & bitOf(a); }

#if INSTINCT_COUNTERS
  ElementCounters& counter(Kind k, Id i) { return kindCounters[kindIndex(k)][i]; }
  const ElementCounters& counter(Kind k, Id i) const { return kindCounters[kindIndex(k)][i]; }
#endif
#if INSTINCT_MONITOR
  // One element's six monitor flags (SPEC §10).
  uint8_t flagsAt(G g) const {
    const G bit = static_cast<G>(g * 6u);
    const uint8_t* p = monitorFlags + (bit >> 3);
    const uint8_t shift = bit & 7;
    const uint16_t w = static_cast<uint16_t>(p[0] | (shift > 2 ? p[1] << 8 : 0));
    return static_cast<uint8_t>((w >> shift) & kAllEvents);
  }
  void setFlagsAt(G g, uint8_t flags) {
    const G bit = static_cast<G>(g * 6u);
    uint8_t* p = monitorFlags + (bit >> 3);
    const uint8_t shift = bit & 7;
    const uint16_t mask = static_cast<uint16_t>(kAllEvents << shift);
    const uint16_t v = static_cast<uint16_t>(flags << shift);
    p[0] = static_cast<uint8_t>((p[0] & ~mask) | v);
    if (shift > 2) p[1] = static_cast<uint8_t>((p[1] & ~(mask >> 8)) | (v >> 8));
  }
  uint8_t monitorFlagsOf(Kind k, Id i) const { return flagsAt(static_cast<G>(base[kindIndex(k)] + i)); }
  void setMonitorFlags(Kind k, Id i, uint8_t flags) {
    const G g = static_cast<G>(base[kindIndex(k)] + i);
    flaggedElements = static_cast<G>(flaggedElements + (flags != 0) - (flagsAt(g) != 0));
    setFlagsAt(g, flags);
  }
#endif
};

}  // namespace instinct
